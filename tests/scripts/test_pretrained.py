"""The policies shipped in resources/policies/: they load through --pretrained, stand up, walk, turn."""

import pytest

from legged_gym.deploy import sim2sim
from legged_gym.evaluation import playback, policies
from legged_gym.evaluation.conditions import NOMINAL
from legged_gym.metrics.falls import STAND_HEIGHT
from legged_gym.metrics.summary import Summary
from legged_gym.scripts import deploy_mujoco, evaluate, play
from legged_gym.utils import runs
from legged_gym.utils.runs import PRETRAINED_ROOT


@pytest.mark.parametrize("task", ["go2_sata", "go2_sata_fast", "go2_sata_no_biomech", "go2_sata_no_growth",
                                  "go2_sata_1000", "go2_sata_robot", "go2_position"])
def test_shipped_export_is_complete_and_small(task):
    folder = PRETRAINED_ROOT / task
    for name in ("policy.pt", "policy.onnx", "deploy.json", "scene.xml", "README.md"):
        assert (folder / name).is_file(), name
    assert sum(f.stat().st_size for f in folder.iterdir() if f.is_file()) < 5_000_000


def test_shipped_training_checkpoint_resumes_ppo(tmp_path):
    from legged_gym.scripts import train
    folder = PRETRAINED_ROOT / "go2_sata_fast" / "training"
    argv = ["--task", "go2_sata_fast", "--log_root", str(tmp_path), "--resume", "--load_run", str(folder),
            "--num_envs", "16", "--sim_threads", "1", "--max_iterations", "1", "--set", "terrain.mesh_type=plane",
            "--set", "train.runner.torch_compile_mode=null"]
    assert train.main(argv) == 0  # PPO continues from the shipped state (critic, optimizers, growth step)
    (run,) = (tmp_path / "go2_sata_fast").iterdir()
    assert {p.name for p in run.glob("model_*.pt")} == {"model_800.pt"}  # iteration 800 run again, saved



def play_shipped(num_envs: int, overrides=(), task="go2_sata", command="1.0,0,0"):
    """4 s of a shipped policy on flat ground at a fixed command: the env and play's summary."""
    args = play.parse_args(["--pretrained", "--task", task, "--num_envs", str(num_envs), "--sim_threads", "1",
                            "--command", command, "--seconds", "4", "--set", "terrain.mesh_type=plane"])
    env, policy = policies.load_exported(*policies.from_command_line(args), overrides)
    summary = Summary(robots=env.num_envs, seconds=args.seconds)
    playback.play(env, policy, args.seconds, args.command, summary, {})
    return env, summary


def test_shipped_policy_stands_up_and_walks_forward_at_1_mps():
    env, summary = play_shipped(8)
    standing = (env.base_height.numpy() > STAND_HEIGHT).mean()
    assert standing >= 0.75  # lying flat at t = 0, most robots up after 4 s
    assert summary.figures(skip_s=2.0)["vel"][0] > 0.5  # loose: the command is 1.0 m/s


def test_the_shipped_robot_policy_stands_up_and_turns_in_place_at_1_radps():
    env, summary = play_shipped(8, task="go2_sata_robot", command="0,0,1.0")
    assert (env.base_height.numpy() > STAND_HEIGHT).mean() >= 0.75
    assert summary.figures(skip_s=2.0)["vel"][2] > 0.5  # loose: the command is 1 rad/s


def test_pretrained_with_a_run_is_a_clear_error(capsys):
    assert play.main(["--pretrained", "--load_run", "some_run"]) == 2
    assert "drop --policy / --load_run" in capsys.readouterr().err


def test_pretrained_for_a_task_without_one_is_a_clear_error(capsys, monkeypatch, tmp_path):
    (tmp_path / "go2_sata").mkdir()
    (tmp_path / "go2_sata" / "deploy.json").write_text("{}")
    monkeypatch.setattr(runs, "PRETRAINED_ROOT", tmp_path)  # a task without a shipped policy, whichever ships
    assert evaluate.main(["--pretrained", "--task", "go2_sata_no_growth"]) == 2
    err = capsys.readouterr().err
    assert "No pretrained policy is shipped for task 'go2_sata_no_growth'" in err and "go2_sata" in err


def test_deploy_loop_agrees_with_play_on_the_nominal_robot():
    _, played = play_shipped(1, NOMINAL)
    deployed = sim2sim.rollout(PRETRAINED_ROOT / "go2_sata", [1.0, 0.0, 0.0], played.seconds)
    a, b = played.figures(), deployed.figures()
    assert abs(a["vel"][0] - b["vel"][0]) <= 0.1 * abs(a["vel"][0])
    assert abs(a["tau_mean"] - b["tau_mean"]) <= 0.1 * a["tau_mean"]


def test_deploy_loop_runs_the_shipped_policy(capsys):
    assert deploy_mujoco.main(["--pretrained", "--seconds", "0.5"]) == 0
    assert "estimator error" in capsys.readouterr().out


def test_evaluate_under_latency_and_on_the_nominal_robot_keeps_its_last_line(capsys, monkeypatch):
    built = []
    run_protocol = evaluate.run_protocol

    def recording(make, robots, seconds):
        return run_protocol(lambda terrain, n: built.append(make(terrain, n)) or built[-1], robots, seconds)
    monkeypatch.setattr(evaluate, "run_protocol", recording)
    argv = ["--pretrained", "--robots", "1", "--seconds", "0.2", "--sim_threads", "1"]
    assert evaluate.main([*argv, "--latency_ms", "20", "--nominal"]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert out[-1].startswith("eval: flat_vx_err=") and "conditions: latency 20 ms, nominal robot" in out
    env = built[0][0]
    assert env.actuator.delay.delay.unique().tolist() == [4] and (env.added_mass == 0).all()
    assert (env.friction == 1).all() and not env.cfg.domain_rand.push_robots
    assert evaluate.main([*argv, "--latency_ms", "7"]) == 2
    assert "not a whole number of 5 ms physics substeps" in capsys.readouterr().err


def test_evaluate_over_seeds_prints_each_seed_and_their_mean_last(capsys, monkeypatch):
    seeds = []
    run_protocol = evaluate.run_protocol

    def recording(make, robots, seconds):
        def make_and_note(terrain, num_envs):
            env, policy = make(terrain, num_envs)
            seeds.append(env.cfg.env.seed)
            return env, policy
        return run_protocol(make_and_note, robots, seconds)
    monkeypatch.setattr(evaluate, "run_protocol", recording)
    argv = ["--pretrained", "--robots", "1", "--seconds", "0.2", "--sim_threads", "1"]
    assert evaluate.main([*argv, "--seeds", "1,2"]) == 0
    assert seeds == [1, 1, 2, 2]  # each seed's env on both terrains
    out = capsys.readouterr().out.strip().splitlines()
    per_seed = [line for line in out if line.startswith("seed ")]
    assert [line.split(":")[0] for line in per_seed] == ["seed 1", "seed 2"]
    assert any(line.startswith("over seeds 1,2: flat_vx_err=") for line in out)

    def rough(line):
        return float(line.split("rough_vx_err=")[1].split()[0])
    assert out[-1].startswith("eval: ")
    assert rough(out[-1]) == pytest.approx(sum(map(rough, per_seed)) / 2, abs=1e-3)
    assert evaluate.main([*argv, "--seed", "2"]) == 0  # one seed: the protocol's output, its last line that seed's
    assert capsys.readouterr().out.strip().splitlines()[-1] == per_seed[1].removeprefix("seed 2: ")


@pytest.mark.parametrize("argv, message", [(["--seeds", "1,x"], "whole numbers separated by commas"),
                                           (["--seeds", "1,1"], "repeats a seed"),
                                           (["--seeds", "1,2", "--seed", "3"], "not both"),
                                           (["--seeds", "1,2", "--record"], "give one seed")])
def test_evaluate_names_the_fix_for_a_wrong_seed_list(argv, message, capsys):
    with pytest.raises(SystemExit) as stop:
        evaluate.main(["--pretrained", *argv])
    assert stop.value.code == 2 and message in capsys.readouterr().err


def test_deploy_go2_pretrained_defaults_to_the_policy_trained_for_latency():
    from legged_gym.deploy.controller import Controller
    from legged_gym.scripts import deploy_go2
    args = deploy_go2.parse_args(["--pretrained", "--net", "lo"])
    assert args.pretrained == "go2_sata_robot"
    lo, hi = Controller(runs.pretrained_policy_dir(args.pretrained)).trained_latency_ms
    assert lo == 0 and hi >= 20
    assert deploy_go2.parse_args(["--pretrained", "go2_sata", "--net", "lo"]).pretrained == "go2_sata"
