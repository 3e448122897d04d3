"""play.py, the export, the standalone deploy loop and the curves plot, on a policy trained for two iterations."""

import json

import imageio.v2 as imageio
import numpy as np
import onnx
import pytest
import torch
from onnx.reference import ReferenceEvaluator

from legged_gym.deploy import sim2sim
from legged_gym.deploy.controller import Controller
from legged_gym.deploy.observation import RobotState
from legged_gym.evaluation import playback, policies
from legged_gym.metrics.summary import Summary
from legged_gym.scripts import deploy_mujoco, play


def play_args(log_root, *extra):
    return ["--task", "go2_sata", "--log_root", str(log_root), "--num_envs", "2", "--sim_threads", "1", *extra]


def test_video_has_the_expected_frames_and_shows_the_robot(log_root, tmp_path):
    out = tmp_path / "robot.mp4"
    assert play.main(play_args(log_root, "--seconds", "1.0", "--video", str(out), "--command", "1.0,0,0")) == 0
    frames = np.stack([frame for frame in imageio.get_reader(out)])  # the reader reports len() = inf
    assert len(frames) == 30
    assert frames[0].std() > 10  # not a uniform frame
    assert not list(tmp_path.glob(".*part*"))


def test_plot_is_written(log_root, tmp_path):
    out = tmp_path / "leg.png"
    assert play.main(play_args(log_root, "--seconds", "0.5", "--plot", str(out))) == 0
    assert out.stat().st_size > 10_000


def test_exported_graphs_reproduce_the_pytorch_policy(log_root):
    args = play.parse_args(play_args(log_root))
    env, policy, path = policies.load(*policies.from_command_line(args))
    export_dir = play.export_policy(policy, env, path.parent / "exported")
    for _ in range(5):
        obs, *_ = env.step(policy(env.get_observations()))
    with torch.no_grad():
        expected = policy(obs).numpy()
    inputs = (obs["policy"][:, 3:], obs["estimator_history"])
    scripted = torch.jit.load(str(export_dir / "policy.pt"))
    with torch.no_grad():
        jit_out = torch.cat([scripted(o[None], h[None]) for o, h in zip(*inputs)]).numpy()
    assert np.allclose(jit_out, expected, atol=1e-5)
    session = ReferenceEvaluator(onnx.load(str(export_dir / "policy.onnx")))
    onnx_out = np.concatenate([session.run(None, {"obs": o[None].numpy(), "history": h[None].numpy()})[0]
                               for o, h in zip(*inputs)])
    assert np.allclose(onnx_out, expected, atol=1e-4)
    spec = json.loads((export_dir / "deploy.json").read_text())
    assert spec["actuator"]["kappa"] == 5.0 and spec["actuator"]["tau_limit"] == 23.5
    assert spec["control"]["policy_frequency"] == 200.0 and len(spec["joint_names"]) == 12


def test_deploy_loop_agrees_with_play(log_root):
    args = play.parse_args(play_args(log_root, "--command", "1.0,0,0", "--num_envs", "1"))
    env, policy, path = policies.load(*policies.from_command_line(args))
    export_dir = play.export_policy(policy, env, path.parent / "exported")
    summary = Summary(robots=1, seconds=3.0)
    args.seconds = 3.0
    playback.play(env, policy, args.seconds, args.command, summary, {})
    deployed = sim2sim.rollout(export_dir, [1.0, 0.0, 0.0], 3.0)
    # a two-iteration policy barely moves: loose agreement on velocity, torque and fatigue
    assert abs(summary.figures()["vel"][0] - deployed.figures()["vel"][0]) < 0.15
    assert summary.figures()["tau_mean"] == pytest.approx(deployed.figures()["tau_mean"], rel=0.5)


def test_the_controller_of_a_sent_torques_export_keeps_what_it_sent_newest_first(sent_log_root):
    args = play.parse_args(["--task", "go2_sata_robot_sent", "--log_root", str(sent_log_root), "--num_envs", "1",
                            "--sim_threads", "1"])
    env, policy, path = policies.load(*policies.from_command_line(args))
    controller = Controller(play.export_policy(policy, env, path.parent / "exported"))
    assert controller.sent_frames == 5
    q0, zeros = np.asarray(controller.spec["default_joint_pos"]), np.zeros(12)
    controller.act(RobotState(np.array([1.0, 0, 0, 0]), np.zeros(3), np.array([0, 0, 9.81]), q0, zeros), [1, 0, 0])
    sent = [controller.motor_command(q0, zeros).tau.copy() for _ in range(3)]
    assert np.array_equal(controller.sent, np.stack([*sent[::-1], zeros, zeros]))
    controller.reset()
    assert not controller.sent.any()


def test_playing_an_export_matches_playing_its_checkpoint(log_root):
    def figures(args):
        args = play.parse_args(play_args(log_root, "--command", "1.0,0,0", "--num_envs", "1", "--seconds", "1",
                                         "--set", "terrain.mesh_type=plane",
                                         *args))
        env, policy = policies.load(*policies.from_command_line(args))[:2]
        summary = Summary(robots=1, seconds=1.0)
        playback.play(env, policy, args.seconds, args.command, summary, {})
        return summary.figures()
    args = play.parse_args(play_args(log_root))
    env, policy, path = policies.load(*policies.from_command_line(args))
    export_dir = play.export_policy(policy, env, path.parent / "exported")
    from_checkpoint, from_export = figures([]), figures(["--policy", str(export_dir)])
    assert from_export["vel"][0] == pytest.approx(from_checkpoint["vel"][0], abs=1e-3)
    assert from_export["tau_mean"] == pytest.approx(from_checkpoint["tau_mean"], rel=1e-3)


def test_no_runs_is_a_clear_error(tmp_path, capsys):
    assert play.main(["--task", "go2_sata", "--log_root", str(tmp_path)]) == 2
    assert "No run with checkpoints" in capsys.readouterr().err


def test_missing_checkpoint_is_a_clear_error(log_root, capsys):
    assert play.main(play_args(log_root, "--checkpoint", "77")) == 2
    assert "model_77.pt not in" in capsys.readouterr().err


def test_video_in_missing_folder_is_a_clear_error(log_root, tmp_path, capsys):
    out = tmp_path / "nope" / "robot.mp4"
    assert play.main(play_args(log_root, "--video", str(out))) == 2
    assert "does not exist" in capsys.readouterr().err
    assert not (tmp_path / "nope").exists()


def test_viewer_without_display_is_a_clear_error(log_root, monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert play.main(play_args(log_root, "--viewer")) == 2
    assert "needs a display" in capsys.readouterr().err


def test_deploy_without_export_is_a_clear_error(tmp_path, capsys):
    assert deploy_mujoco.main(["--policy", str(tmp_path)]) == 2
    assert "no deploy.json" in capsys.readouterr().err


def test_evaluate_prints_the_protocol_line_for_an_export(log_root, capsys):
    from legged_gym.scripts import evaluate
    args = play.parse_args(play_args(log_root))
    env, policy, path = policies.load(*policies.from_command_line(args))
    export_dir = play.export_policy(policy, env, path.parent / "exported")
    capsys.readouterr()
    assert evaluate.main(["--policy", str(export_dir), "--robots", "1", "--seconds", "0.5", "--sim_threads", "1"]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert out[0].startswith("[1/2] flat: 10 robots") and out[1].startswith("[2/2] rough: 17 robots")  # progress
    assert len(out) == 2 + 1 + 16 + 2  # the table's header and rows, the intervals, the eval line
    assert out[-1].startswith("eval: flat_vx_err=") and "yaw_err=" in out[-1]


@pytest.mark.parametrize("source", ["estimate", "simulator"])
def test_only_the_estimate_source_makes_the_policy_depend_on_the_estimator(log_root, source):
    env, runner, _ = policies.load_runner(*policies.from_command_line(play.parse_args(play_args(log_root))), velocity_source=source)
    policy, obs = runner.get_inference_policy(runner.device), env.get_observations()
    with torch.no_grad():
        before = policy(obs).clone()
        for weight in runner.alg.get_policy().estimator.parameters():
            weight.zero_()
        after = policy(obs)
    assert torch.equal(after, before) == (source == "simulator")


def test_evaluate_with_the_true_velocity_prints_the_protocol_line(log_root, capsys):
    from legged_gym.scripts import evaluate
    argv = ["--log_root", str(log_root), "--robots", "1", "--seconds", "0.5", "--sim_threads", "1", "--true_velocity"]
    assert evaluate.main(argv) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert "actor on the simulator's velocity (a diagnosis, not the protocol)" in out
    assert out[-1].startswith("eval: flat_vx_err=")
    assert evaluate.main(["--pretrained", "--true_velocity"]) == 2
    assert "--true_velocity needs a checkpoint" in capsys.readouterr().err


def test_recorded_evaluations_are_drawn_over_iterations_beside_the_action_std(log_root, tmp_path, capsys):
    import shutil
    from legged_gym.evaluation import records
    from legged_gym.evaluation.curves import read_scalars
    from legged_gym.scripts import evaluate, plot_curves
    (run,) = (log_root / "go2_sata").iterdir()
    copy = tmp_path / "go2_sata" / run.name
    shutil.copytree(run, copy, ignore=shutil.ignore_patterns("exported", "*.mp4"))
    argv = ["--log_root", str(tmp_path), "--robots", "1", "--seconds", "0.5", "--sim_threads", "1", "--record"]
    assert evaluate.main([*argv, "--checkpoint", "0", "--true_velocity"]) == 0
    assert evaluate.main([*argv, "--latency_ms", "20"]) == 0  # the last checkpoint, 20 ms late
    line = capsys.readouterr().out.strip().splitlines()[-1]
    (zero, late) = records.read(copy)
    assert (zero["iteration"], zero["latency_ms"], zero["velocity"]) == ("0", "0.0", "simulator")
    assert (late["iteration"], late["latency_ms"], late["velocity"]) == ("1", "20.0", "estimate")
    assert float(late["rough_vx_err"]) == pytest.approx(float(line.split("rough_vx_err=")[1].split()[0]), abs=5e-4)
    curves = read_scalars([copy], ["Policy/mean_std", "Eval/rough_vx_err"])
    assert curves["Eval/rough_vx_err"] == ([0], [float(zero["rough_vx_err"])])  # the 0 ms rows only
    assert curves["Policy/mean_std"][0] == [0, 1]
    out = tmp_path / "std.png"
    assert plot_curves.main([str(copy), "--panels", "Policy/mean_std,Eval/rough_vx_err", "--out", str(out)]) == 0
    assert out.stat().st_size > 10_000
    assert evaluate.main(["--pretrained", "--record"]) == 2
    assert "--record writes a row of a training run's evaluations" in capsys.readouterr().err


def test_evaluate_without_export_is_a_clear_error(tmp_path, capsys):
    from legged_gym.scripts import evaluate
    assert evaluate.main(["--policy", str(tmp_path)]) == 2
    assert "no deploy.json" in capsys.readouterr().err


def test_learning_curves_png_from_a_run(log_root, tmp_path, capsys):
    from legged_gym.scripts import plot_curves
    (run_dir,) = (log_root / "go2_sata").iterdir()
    out = tmp_path / "curves.png"
    assert plot_curves.main([str(run_dir), "--out", str(out)]) == 0
    assert out.stat().st_size > 10_000
    assert plot_curves.main([str(tmp_path), "--out", str(out)]) == 2
    assert "no TensorBoard events" in capsys.readouterr().err


def test_learning_curves_join_a_resumed_run_without_repeating_iterations(log_root):
    from legged_gym.evaluation.curves import read_scalars
    (run_dir,) = (log_root / "go2_sata").iterdir()
    once, twice = read_scalars([run_dir]), read_scalars([run_dir, run_dir])
    assert once["Growth/G"][0] == [0, 1]
    assert twice == once


def test_labelled_runs_are_drawn_as_one_curve_each(log_root, tmp_path, capsys):
    from legged_gym.scripts import plot_curves
    (run_dir,) = (log_root / "go2_sata").iterdir()
    out = tmp_path / "compare.png"
    assert plot_curves.main([f"a={run_dir}", f"b={run_dir},{run_dir}", "--out", str(out)]) == 0
    assert out.stat().st_size > 10_000
    assert plot_curves.runs_by_label([f"a={run_dir}", f"b={run_dir},{run_dir}"]) == {"a": [run_dir], "b": [run_dir] * 2}
    assert plot_curves.main([f"a={run_dir}", str(run_dir), "--out", str(out)]) == 2
    assert "label every run" in capsys.readouterr().err


def test_learning_curves_over_environment_steps_scale_each_iteration_by_its_samples(log_root, tmp_path):
    from legged_gym.evaluation.curves import over_env_steps, read_scalars, samples_per_iteration
    from legged_gym.scripts import plot_curves
    (run_dir,) = (log_root / "go2_sata").iterdir()
    assert samples_per_iteration(run_dir) == 16 * 24  # the tiny run's robots x steps per rollout
    steps = over_env_steps(read_scalars([run_dir]), 384)
    assert steps["Growth/G"][0] == [384 / 1e6, 768 / 1e6]
    assert plot_curves.main([str(run_dir), "--x", "env_steps", "--out", str(tmp_path / "steps.png")]) == 0


def test_scalars_stored_as_tensor_events_are_read(tmp_path):
    from torch.utils.tensorboard import SummaryWriter
    from tensorboard.compat.proto.summary_pb2 import Summary
    from tensorboard.util.tensor_util import make_tensor_proto
    from legged_gym.evaluation.curves import read_scalars
    writer = SummaryWriter(str(tmp_path))
    for step, value in enumerate((0.5, 0.25)):
        summary = Summary(value=[Summary.Value(tag="Growth/G", tensor=make_tensor_proto(value),
                                               metadata={"plugin_data": {"plugin_name": "scalars"}})])
        writer.file_writer.add_summary(summary, step)
    writer.close()
    assert read_scalars([tmp_path], ["Growth/G"]) == {"Growth/G": ([0, 1], [0.5, 0.25])}


def test_truncated_checkpoints_are_skipped_or_named(log_root, tmp_path, capsys):
    import shutil
    (run,) = (log_root / "go2_sata").iterdir()
    copy = tmp_path / "go2_sata" / run.name
    shutil.copytree(run, copy, ignore=shutil.ignore_patterns("exported", "*.mp4"))
    newest = copy / "model_1.pt"
    newest.write_bytes(newest.read_bytes()[:1000])  # a run killed while saving
    args = ["--task", "go2_sata", "--log_root", str(tmp_path), "--num_envs", "1", "--sim_threads", "1",
            "--seconds", "0.1"]
    assert play.main(args) == 0  # the newest readable one
    assert "skipping unreadable checkpoint" in capsys.readouterr().err
    assert play.main([*args, "--checkpoint", "1"]) == 2
    assert "Cannot read checkpoint" in capsys.readouterr().err


def test_gait_figure_and_line_from_a_rollout(log_root, tmp_path, capsys):
    out = tmp_path / "gait.png"
    assert play.main(play_args(log_root, "--seconds", "2.5", "--gait", str(out), "--command", "0.5,0,0")) == 0
    lines = capsys.readouterr().out.splitlines()
    assert any(line.startswith("gait: duty=") and "coherent=" in line for line in lines)
    assert out.stat().st_size > 5_000


def test_evaluate_on_a_robot_profile_names_its_latency_and_joints(known_robot_file, capsys):
    from legged_gym.scripts import evaluate
    argv = ["--task", "go2_sata_robot", "--pretrained", "--robots", "1", "--seconds", "0.5", "--sim_threads", "1",
            "--profile", str(known_robot_file)]
    assert evaluate.main(argv) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert f"conditions: latency 15 ms, randomized robots, the joints of {known_robot_file}" in out
    assert out[-1].startswith("eval: flat_vx_err=")
    assert evaluate.main([*argv, "--latency_ms", "20"]) == 2
    assert "give --profile or --latency_ms, not both" in capsys.readouterr().err
