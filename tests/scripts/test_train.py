"""train.py end to end on a tiny run: artefacts, TensorBoard tags, resume, bad input, Ctrl-C."""

import pytest
import torch
import yaml
from rsl_rl.runners import OnPolicyRunner
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from legged_gym.scripts import train

TINY = ["--num_envs", "16", "--sim_threads", "1", "--set", "terrain.mesh_type=plane", "--set", "train.runner.save_interval=1",
        "--set", "train.runner.torch_compile_mode=null"]  # compiling costs ~40 s


def run(tmp_path, *extra):
    return train.main(["--task", "go2_sata", "--log_root", str(tmp_path), "--headless", *TINY, *extra])


def only_run(tmp_path):
    (run_dir,) = (tmp_path / "go2_sata").iterdir()
    return run_dir


def test_tiny_run_leaves_checkpoints_configs_and_tensorboard_tags(tmp_path):
    assert run(tmp_path, "--max_iterations", "2") == 0
    run_dir = only_run(tmp_path)
    assert {p.name for p in run_dir.glob("model_*.pt")} == {"model_0.pt", "model_1.pt"}
    assert (run_dir / "env.yaml").exists() and (run_dir / "train.yaml").exists()
    events = EventAccumulator(str(run_dir))
    events.Reload()
    tags = set(events.Tags()["scalars"])
    for tag in ["Loss/surrogate", "Loss/estimator", "Loss/estimator_velocity_error_mps", "Growth/G",
                "Growth/torque_limit", "Growth/policy_frequency", "Episode/rew_tracking_x",
                "Episode/rew_fatigue", "Perf/collection_time", "Perf/learning_time"]:
        assert tag in tags, tag
    saved = torch.load(run_dir / "model_1.pt", weights_only=False)
    assert "estimator_optimizer_state_dict" in saved and saved["env_state"]["growth"]["step_count"] > 0
    assert any(k.startswith("estimator.") for k in saved["actor_state_dict"])


def test_resume_restores_iteration_estimator_and_growth(tmp_path):
    assert run(tmp_path, "--max_iterations", "2", "--run_name", "first") == 0
    first = only_run(tmp_path)
    saved = torch.load(first / "model_1.pt", weights_only=False)
    args = train.parse_args(["--task", "go2_sata", "--log_root", str(tmp_path), *TINY, "--resume"])
    runner, _, log_dir = train.setup(args)
    assert runner.current_learning_iteration == 1
    env = runner.env
    assert env.growth.step_count == saved["env_state"]["growth"]["step_count"]
    stopped = env.growth.__class__(env.cfg.growth, env.cfg.sim.dt)
    stopped.load_state_dict(saved["env_state"]["growth"])
    assert env.G == stopped.G and env.G > 0.128
    estimator_state = runner.alg.estimator_optimizer.state_dict()["state"]
    assert estimator_state and torch.equal(estimator_state[0]["exp_avg"],
                                           saved["estimator_optimizer_state_dict"]["state"][0]["exp_avg"])
    assert log_dir != first


def test_widen_starts_the_sent_torques_task_from_a_go2_sata_checkpoint_acting_as_before(tmp_path):
    assert run(tmp_path, "--max_iterations", "1") == 0
    saved = torch.load(only_run(tmp_path) / "model_0.pt", weights_only=False)
    args = train.parse_args(["--task", "go2_sata_robot_sent", "--log_root", str(tmp_path), *TINY, "--resume",
                             "--widen", "--load_run", str(only_run(tmp_path))])
    runner, _, _ = train.setup(args)
    old = saved["actor_state_dict"]["mlp.0.weight"].shape[1]
    for net, key in ((runner.alg.actor, "actor_state_dict"), (runner.alg.critic, "critic_state_dict")):
        weight, before = net.state_dict()["mlp.0.weight"], saved[key]["mlp.0.weight"]
        added = weight.shape[1] - before.shape[1]
        assert added == 60
        assert torch.equal(weight[:, :old], before[:, :old]) and torch.equal(weight[:, old + added:], before[:, old:])
        assert not weight[:, old:old + added].any()
    moments = [s["exp_avg_sq"].shape for s in runner.alg.optimizer.state_dict()["state"].values()]
    assert (512, old + 60) in moments and (512, old + 63) in moments


@pytest.mark.parametrize("extra, words", [(["--widen"], "add --resume"),
                                          (["--resume", "--widen"], "--widen needs a checkpoint with fewer")])
def test_widen_without_resume_or_onto_the_same_observation_is_a_clear_error(tmp_path, capsys, extra, words):
    assert run(tmp_path, "--max_iterations", "1") == 0
    assert run(tmp_path, *extra) == 2
    assert words in capsys.readouterr().err


def test_resume_without_runs_is_a_clear_error(tmp_path, capsys):
    assert run(tmp_path, "--resume") == 2
    assert "No run with checkpoints" in capsys.readouterr().err


def test_missing_load_run_is_a_clear_error(tmp_path, capsys):
    assert run(tmp_path, "--resume", "--load_run", "nope") == 2
    assert "Run 'nope' not found" in capsys.readouterr().err


def test_checkpoint_of_other_networks_is_a_clear_error(tmp_path, capsys):
    assert run(tmp_path, "--max_iterations", "1", "--set", "train.policy.actor_hidden_dims=[32, 32, 32]") == 0
    assert run(tmp_path, "--resume") == 2
    assert "does not fit this task's networks" in capsys.readouterr().err


def test_unknown_task_is_a_clear_error(tmp_path, capsys):
    assert train.main(["--task", "go2", "--log_root", str(tmp_path)]) == 2
    assert "Unknown task 'go2'" in capsys.readouterr().err


@pytest.mark.skipif(torch.cuda.is_available(), reason="checks the no-CUDA message")
def test_cuda_without_cuda_is_a_clear_error(tmp_path, capsys):
    assert run(tmp_path, "--rl_device", "cuda") == 2
    assert "no CUDA device" in capsys.readouterr().err


def test_ctrl_c_keeps_a_checkpoint_and_names_the_iterations_left(tmp_path, monkeypatch, capsys):
    learn = OnPolicyRunner.learn

    def interrupted(self, num_learning_iterations, init_at_random_ep_len=False):
        learn(self, 1, init_at_random_ep_len)
        raise KeyboardInterrupt

    monkeypatch.setattr(OnPolicyRunner, "learn", interrupted)
    assert run(tmp_path, "--max_iterations", "5", "--set", "train.runner.save_interval=50") == 130
    run_dir = only_run(tmp_path)
    assert (run_dir / "model_0.pt").exists()
    torch.load(run_dir / "model_0.pt", weights_only=False)
    # a resume runs the saved iteration again: 0-4 is the rest of the 5 asked for
    assert f"iterations 0-4) with --resume --load_run {run_dir.name} --max_iterations 5" in capsys.readouterr().err


@pytest.mark.parametrize("value", ["0", "-5"])
def test_max_iterations_below_one_is_a_clear_error_and_makes_no_run(tmp_path, capsys, value):
    assert run(tmp_path, "--max_iterations", value) == 2
    assert "--max_iterations must be at least 1" in capsys.readouterr().err
    assert not (tmp_path / "go2_sata").exists()


def test_a_run_for_a_robot_profile_records_it_in_its_config(tmp_path, known_robot_file):
    argv = ["--task", "go2_sata_robot", "--log_root", str(tmp_path), "--headless", *TINY, "--max_iterations", "1",
            "--profile", str(known_robot_file)]
    assert train.main(argv) == 0
    (run_dir,) = (tmp_path / "go2_sata_robot").iterdir()
    env_yaml = yaml.safe_load((run_dir / "env.yaml").read_text())
    assert env_yaml["domain_rand"]["joint_dynamics"]["profile"] == str(known_robot_file)
    assert env_yaml["latency"]["substeps"] == [2, 4]
    assert train.main([*argv[:-1], str(tmp_path / "missing.json")]) == 2
