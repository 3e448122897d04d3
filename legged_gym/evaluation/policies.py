"""Where an evaluated policy comes from (a checkpoint, an export, or the shipped one) and the env it runs in,
always at deployment conditions; the one home of that logic for play, evaluate, fit_estimator, the
robustness suite and the ablation. Plain values in, (env, policy) out: no command line is read here but in
`from_args`.
"""

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Optional, Sequence

from rsl_rl.runners import OnPolicyRunner

from legged_gym.envs import task_registry
from legged_gym.evaluation.conditions import DEPLOYMENT
from legged_gym.schedules import final_stage
from legged_gym.utils.cli import apply_settings
from legged_gym.utils.config import apply_overrides, load_yaml
from legged_gym.utils.errors import ConfigError
from legged_gym.deploy.export import ExportedPolicy
from legged_gym.utils.runs import LOG_ROOT, find_checkpoint, load_checkpoint, pretrained_policy_dir, resolve_device


@dataclass(frozen=True)
class PolicySource:
    """An export folder (the shipped policies are exports), or a checkpoint of a training run of `task`."""
    task: str = "go2_sata"
    export: Optional[Path] = None
    log_root: Path = LOG_ROOT
    load_run: Optional[str] = None
    checkpoint: int = -1  # -1: the run's last

    @classmethod
    def shipped(cls, task: str) -> "PolicySource":
        return cls(task=task, export=pretrained_policy_dir(task))

    @classmethod
    def from_args(cls, args) -> "PolicySource":
        """--pretrained, --policy, or --load_run / --checkpoint of --task under --log_root."""
        if args.pretrained:
            if args.policy or args.load_run:
                raise ConfigError("--pretrained plays the shipped policy; drop --policy / --load_run, or drop "
                                  "--pretrained.")
            return cls.shipped(args.task)
        return cls(args.task, Path(args.policy) if args.policy else None, Path(getattr(args, "log_root", LOG_ROOT)),
                   args.load_run, args.checkpoint)


@dataclass(frozen=True)
class EnvSettings:
    """The knobs a caller sets on the env and the learner; None leaves the config's value."""
    num_envs: Optional[int] = None
    seed: Optional[int] = None
    sim_threads: Optional[int] = None
    overrides: Sequence[str] = ()  # as --set: "section.field=v", "train.section.field=v"
    rl_device: str = "cpu"
    experiment_name: Optional[str] = None

    @classmethod
    def from_args(cls, args, **changes) -> "EnvSettings":
        given = cls(args.num_envs, args.seed, args.sim_threads, tuple(args.set), args.rl_device, args.experiment_name)
        return dataclasses.replace(given, **changes)

    def apply(self, env_cfg, train_cfg) -> None:
        apply_settings(env_cfg, train_cfg, num_envs=self.num_envs, seed=self.seed, sim_threads=self.sim_threads,
                       experiment_name=self.experiment_name, overrides=self.overrides)


def from_command_line(args, **settings) -> tuple[PolicySource, EnvSettings]:
    """A script's policy source and env settings from its parsed command line; `settings` replace the line's."""
    return PolicySource.from_args(args), EnvSettings.from_args(args, **settings)


def add_policy_args(p) -> None:
    p.add_argument("--policy", help="an exported policy folder (with deploy.json) instead of a checkpoint")
    p.add_argument("--pretrained", action="store_true",
                   help="the policy shipped for --task in resources/policies/<task>/ (with the default --task: go2_sata, "
                        "the paper's; deploy_go2.py's --pretrained alone is go2_sata_robot)")


def load(source: PolicySource, settings: EnvSettings = EnvSettings(), extra_overrides=(),
         velocity_source: str = "estimate"):
    """(env, policy, where it came from: the export folder or the checkpoint) at deployment conditions."""
    if source.export is not None:
        if velocity_source != "estimate":
            raise ConfigError("--true_velocity needs a checkpoint (--load_run/--checkpoint): an export has its "
                              "estimator built in.")
        return (*load_exported(source, settings, extra_overrides), source.export)
    env, runner, path = load_runner(source, settings, extra_overrides, velocity_source)
    return env, runner.get_inference_policy(runner.device), path


def load_exported(source: PolicySource, settings: EnvSettings = EnvSettings(), extra_overrides=(),
                  trained_latency: bool = False):
    """Env at deployment conditions and an exported policy, on the task it was exported from."""
    policy = ExportedPolicy(source.export)
    task = policy.spec["task"] or source.task
    env_cfg, train_cfg = task_registry.get_env_cfg(task), task_registry.get_train_cfg(task)
    trained = Path(source.export) / "training" / "env.yaml"  # a shipped policy's run: the world it was trained in,
    if trained.is_file():  # where its task's config has moved on since (go2_sata_robot's did)
        load_yaml(env_cfg, trained)
    env_cfg.latency.trained = tuple(policy.spec["control"]["latency"]["trained_substeps"])
    if policy.spec["actuator"]["type"] == "biomechanical":  # where its Hill stage ran when it was exported
        env_cfg.actuator.hill_on_motor = policy.spec["actuator"].get("hill_on_motor", False)
    # the joints it was trained with (an export from before these entries: SATA's stops, the MJCF's joints)
    env_cfg.asset.mechanical_stops = policy.spec.get("joint_stops", "trained") == "mechanical"
    env_cfg.domain_rand.joint_dynamics.randomize = policy.spec.get("joint_dynamics", {}).get("randomized", False)
    deployment_overrides(settings, env_cfg, train_cfg, extra_overrides, trained_latency)
    return task_registry.make_env(task, env_cfg), policy


def deployment_overrides(settings: EnvSettings, env_cfg, train_cfg, extra_overrides,
                         trained_latency: bool = False) -> None:
    """The training's last stage, deployment conditions, then the caller's settings, then its overrides: the later
    wins. The latency range the config was trained with is kept for the export before deployment's own applies;
    `trained_latency` keeps that range instead of deployment's none (a real robot's latency, for fitting the
    estimator)."""
    env_cfg.latency.trained = env_cfg.latency.trained or tuple(env_cfg.latency.substeps)
    final_stage(env_cfg)
    apply_overrides(env_cfg, DEPLOYMENT)
    if trained_latency:
        env_cfg.latency.substeps = env_cfg.latency.trained
    settings.apply(env_cfg, train_cfg)
    apply_overrides(env_cfg, list(extra_overrides))


def load_runner(source: PolicySource, settings: EnvSettings = EnvSettings(), extra_overrides=(),
                velocity_source: str = "estimate", trained_latency: bool = False):
    """Env at deployment conditions and a runner restored from a checkpoint, its actor on the estimate
    (or, for diagnosis, `velocity_source="simulator"`: on the simulator's velocity)."""
    env_cfg = task_registry.get_env_cfg(source.task)
    train_cfg = task_registry.get_train_cfg(source.task)
    settings.apply(env_cfg, train_cfg)
    path = find_checkpoint(source.log_root, train_cfg.runner.experiment_name, source.load_run, source.checkpoint)
    for cfg, name in ((env_cfg, "env.yaml"), (train_cfg, "train.yaml")):
        if (path.parent / name).is_file():
            load_yaml(cfg, path.parent / name)
    deployment_overrides(settings, env_cfg, train_cfg, extra_overrides, trained_latency)  # ...over the run's own
    device = resolve_device(settings.rl_device)
    env = task_registry.make_env(source.task, env_cfg, device=device)
    runner = deployment_runner(env, train_cfg, device, velocity_source)
    load_checkpoint(runner, path)
    return env, runner, path


def deployment_runner(env, train_cfg, device: str, velocity_source: str = "estimate") -> OnPolicyRunner:
    """A runner without a log folder; its actor acts on its estimate, as deployed, by default."""
    return OnPolicyRunner(env, train_cfg.to_rsl_rl(env.cfg.obs_scales.lin_vel, velocity_source), None, device)
