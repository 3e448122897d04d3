"""Where an evaluated policy comes from: a checkpoint, an export, or the shipped one, always at deployment
conditions; the one home of that logic for play, evaluate, fit_estimator and the robustness suite."""

from pathlib import Path

from rsl_rl.runners import OnPolicyRunner

from legged_gym.envs import task_registry
from legged_gym.evaluation.conditions import DEPLOYMENT
from legged_gym.utils import cli
from legged_gym.utils.config import apply_overrides, load_yaml
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.export import ExportedPolicy
from legged_gym.utils.runs import find_checkpoint, load_checkpoint, pretrained_policy_dir, resolve_device


def add_policy_args(p) -> None:
    p.add_argument("--policy", help="an exported policy folder (with deploy.json) instead of a checkpoint")
    p.add_argument("--pretrained", action="store_true",
                   help="the policy shipped with the package, resources/policies/<task>/")


def resolve_pretrained(args) -> None:
    """--pretrained is --policy with the shipped export of the task."""
    if args.pretrained:
        if args.policy or args.load_run:
            raise ConfigError("--pretrained plays the shipped policy; drop --policy / --load_run, or drop --pretrained.")
        args.policy, args.pretrained = str(pretrained_policy_dir(args.task)), False


def load_exported(args, extra_overrides=()):
    """Env at deployment conditions and an exported policy, on the task it was exported from."""
    policy = ExportedPolicy(Path(args.policy))
    task = policy.spec["task"] or args.task
    env_cfg, train_cfg = task_registry.get_env_cfg(task), task_registry.get_train_cfg(task)
    deployment_overrides(args, env_cfg, train_cfg, extra_overrides)
    return task_registry.make_env(task, env_cfg), policy


def deployment_overrides(args, env_cfg, train_cfg, extra_overrides) -> None:
    """Deployment conditions, then the command line, then the caller's overrides: the later wins."""
    apply_overrides(env_cfg, DEPLOYMENT)
    cli.apply_args(args, env_cfg, train_cfg)
    apply_overrides(env_cfg, list(extra_overrides))


def load_policy(args, extra_overrides=(), velocity_source: str = "estimate"):
    """Env at deployment conditions and the inference policy of a checkpoint; ConfigError on mistakes."""
    env, runner, path = load_runner(args, extra_overrides, velocity_source)
    return env, runner.get_inference_policy(runner.device), path


def load_runner(args, extra_overrides=(), velocity_source: str = "estimate"):
    """Env at deployment conditions and a runner restored from a checkpoint, its actor on the estimate
    (or, for diagnosis, `velocity_source="simulator"`: on the simulator's velocity)."""
    env_cfg = task_registry.get_env_cfg(args.task)
    train_cfg = task_registry.get_train_cfg(args.task)
    cli.apply_args(args, env_cfg, train_cfg)
    path = find_checkpoint(args.log_root, train_cfg.runner.experiment_name, args.load_run, args.checkpoint)
    for cfg, name in ((env_cfg, "env.yaml"), (train_cfg, "train.yaml")):
        if (path.parent / name).is_file():
            load_yaml(cfg, path.parent / name)
    deployment_overrides(args, env_cfg, train_cfg, extra_overrides)  # ...over the run's own settings
    device = resolve_device(args.rl_device)
    env = task_registry.make_env(args.task, env_cfg, device=device)
    runner = deployment_runner(env, train_cfg, device, velocity_source)
    load_checkpoint(runner, path)
    return env, runner, path


def deployment_runner(env, train_cfg, device: str, velocity_source: str = "estimate") -> OnPolicyRunner:
    """A runner without a log folder; its actor acts on its estimate, as deployed, by default."""
    return OnPolicyRunner(env, train_cfg.to_rsl_rl(env.cfg.obs_scales.lin_vel, velocity_source), None, device)
