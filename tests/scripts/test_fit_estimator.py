"""fit_estimator.py: regresses only the estimator, on the deployed policy's rollouts, into a new run folder."""

import shutil

import torch

from legged_gym.evaluation import estimator_fit, policies
from legged_gym.scripts import fit_estimator, play
from legged_gym.utils.runs import checkpoints


def fit_args(root, *extra):
    return ["--task", "go2_sata", "--log_root", str(root), "--num_envs", "8", "--sim_threads", "1",
            "--set", "terrain.mesh_type=plane", *extra]


def test_fitting_lowers_the_estimate_error_on_the_collected_rollouts(log_root):
    args = fit_estimator.parse_args(fit_args(log_root))
    env, runner, _ = policies.load_runner(*policies.from_command_line(args))
    actor = runner.alg._raw_actor
    history, target = estimator_fit.collect(env, runner.get_inference_policy("cpu"), 0.5)
    before = (actor.estimate_velocity(history) - target).square().mean().item()
    estimator_fit.fit(actor, history, target, epochs=30, lr=1e-3, mixed_precision=False)
    after = (actor.estimate_velocity(history) - target).square().mean().item()
    assert after < 0.5 * before


def test_saves_a_new_run_with_only_the_estimator_changed(log_root, tmp_path):
    (run,) = (log_root / "go2_sata").iterdir()
    shutil.copytree(run, tmp_path / "go2_sata" / run.name)
    source = max(checkpoints(tmp_path / "go2_sata" / run.name).items())[1]
    untouched = source.read_bytes()
    argv = fit_args(tmp_path, "--load_run", run.name, "--rounds", "1", "--seconds", "0.3", "--epochs", "2")
    assert fit_estimator.main(argv) == 0
    fitted_run = tmp_path / "go2_sata" / f"{run.name}_estimator"
    assert {p.name for p in fitted_run.iterdir()} == {source.name, "env.yaml", "train.yaml"}
    assert source.read_bytes() == untouched
    old = torch.load(source, weights_only=False)["actor_state_dict"]
    new = torch.load(fitted_run / source.name, weights_only=False)["actor_state_dict"]
    changed = {k for k in old if not torch.equal(old[k], new[k])}
    assert changed and all(k.startswith("estimator.") for k in changed)
    assert play.main(["--task", "go2_sata", "--log_root", str(tmp_path), "--load_run", fitted_run.name,
                      "--num_envs", "2", "--sim_threads", "1", "--seconds", "0.2"]) == 0


def test_unknown_run_is_a_clear_error(log_root, capsys):
    assert fit_estimator.main(fit_args(log_root, "--load_run", "no_such_run")) == 2
    assert "not found" in capsys.readouterr().err


def export(log_root, out):
    env, policy, _ = policies.load(*policies.from_command_line(play.parse_args(fit_args(log_root))))
    return play.export_policy(policy, env, out)


def test_refits_an_export_into_a_new_export_with_only_the_estimator_changed(log_root, tmp_path):
    source = export(log_root, tmp_path / "exported")
    argv = fit_args(tmp_path, "--policy", str(source), "--rounds", "1", "--seconds", "0.3", "--epochs", "2")
    assert fit_estimator.main(argv) == 0
    (fitted,) = (tmp_path / "go2_sata").glob("*_export_estimator")
    old = torch.jit.load(str(source / "policy.pt")).state_dict()
    new = torch.jit.load(str(fitted / "policy.pt")).state_dict()
    changed = {k for k in old if not torch.equal(old[k], new[k])}
    assert changed and all(k.startswith("estimator.") for k in changed)
    assert play.main(["--policy", str(fitted), "--num_envs", "2", "--sim_threads", "1", "--seconds", "0.2"]) == 0


def test_export_of_other_networks_is_a_clear_error(log_root, tmp_path, capsys):
    source = export(log_root, tmp_path / "exported")
    argv = fit_args(tmp_path, "--policy", str(source), "--set", "train.estimator.hidden_dims=[64,32]")
    assert fit_estimator.main(argv) == 2
    assert "does not fit" in capsys.readouterr().err


def test_a_policy_trained_with_latency_is_fitted_with_that_latency():
    args = fit_estimator.parse_args(["--task", "go2_sata_robot", "--pretrained", "--num_envs", "2", "--sim_threads",
                                     "1", "--set", "terrain.mesh_type=plane"])
    env, _, _ = estimator_fit.load_export(*policies.from_command_line(args))
    assert env.latency_range == (0, 6)  # the 0-30 ms its deploy.json says it was trained for
    args = fit_estimator.parse_args(fit_args("logs", "--pretrained"))
    env, _, _ = estimator_fit.load_export(*policies.from_command_line(args))
    assert env.latency_range == (0, 0)  # go2_sata was trained with none
