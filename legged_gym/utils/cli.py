"""The legged_gym command line shared by train.py (and the scripts built on it)."""

import argparse

from pathlib import Path

from legged_gym.utils.config import apply_overrides
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.runs import ROBOT_POLICY, pretrained_policy_dir
from legged_gym.utils.task_registry import task_registry


def parser(description: str) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--task", default="go2_sata", help=f"one of: {', '.join(task_registry.names)}")
    p.add_argument("--num_envs", type=int, help="number of simulated robots")
    p.add_argument("--seed", type=int, help="seed of the env and of the networks")
    p.add_argument("--headless", action="store_true", help="accepted for legged_gym compatibility; nothing opens a window")
    p.add_argument("--sim_threads", type=int, help="mujoco.batch threads (0: all cores)")
    p.add_argument("--rl_device", default="cpu", help="cpu, cuda or cuda:N for the learner")
    p.add_argument("--experiment_name", help="logs/<experiment_name>/... (default: the task name)")
    p.add_argument("--run_name", help="suffix of the run folder")
    p.add_argument("--load_run", help="run folder to load (default: the latest with checkpoints)")
    p.add_argument("--checkpoint", type=int, default=-1, help="iteration to load (default: the last)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a config field; env fields as 'section.field=v', training fields as 'train.section.field=v'")
    return p


def apply_args(args, env_cfg, train_cfg) -> None:
    """Fold the common flags and the --set overrides into the two configs."""
    apply_settings(env_cfg, train_cfg, num_envs=args.num_envs, seed=args.seed, sim_threads=args.sim_threads,
                   experiment_name=args.experiment_name, run_name=args.run_name, overrides=args.set)


def apply_settings(env_cfg, train_cfg, num_envs=None, seed=None, sim_threads=None, experiment_name=None,
                   run_name=None, overrides=()) -> None:
    """The common settings, each left as the config has it when None; `overrides` as --set takes them
    ("section.field=v" for the env, "train.section.field=v" for training)."""
    if num_envs is not None:
        env_cfg.env.num_envs = num_envs
    if seed is not None:
        env_cfg.env.seed = train_cfg.seed = seed
    if sim_threads is not None:
        env_cfg.sim.threads = sim_threads
    if experiment_name:
        train_cfg.runner.experiment_name = experiment_name
    if run_name:
        train_cfg.runner.run_name = run_name
    if not train_cfg.runner.experiment_name:
        train_cfg.runner.experiment_name = env_cfg.name
    apply_overrides(env_cfg, [s for s in overrides if not s.startswith("train.")])
    apply_overrides(train_cfg, [s[len("train."):] for s in overrides if s.startswith("train.")])


def labelled(pairs: list[str], flag: str) -> dict[str, str]:
    """{label: value} of `LABEL=VALUE` arguments; ConfigError naming `flag` on a malformed one."""
    out = {}
    for pair in pairs:
        label, sep, value = pair.partition("=")
        if not sep or not label or not value:
            raise ConfigError(f"{flag} takes LABEL=PATH, got '{pair}'.")
        out[label] = value
    return out


def parse_command(text: str) -> list[float]:
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 3:
        raise argparse.ArgumentTypeError(f"--command must be vx,vy,yaw (three numbers), got '{text}'")
    return values


def add_export_source(p: argparse.ArgumentParser, policy_help: str = "an exported policy folder (with deploy.json)",
                      default: str = ROBOT_POLICY, default_help: str = "") -> None:
    """--policy <export folder> or --pretrained [TASK], one of them required, as the robot-side scripts take."""
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("--policy", help=policy_help)
    source.add_argument("--pretrained", metavar="TASK", nargs="?", const=default,
                        help=f"the policy shipped for TASK in resources/policies/ (default {default}{default_help})")


def export_dir(args) -> Path:
    """The export folder `add_export_source`'s arguments name (ConfigError for a task with none shipped)."""
    return pretrained_policy_dir(args.pretrained) if args.pretrained else Path(args.policy)

