"""Fit a trained policy's velocity estimator at deployment conditions: the recipe's last stage.

    python legged_gym/scripts/fit_estimator.py --task=go2_sata [--load_run RUN [--checkpoint N] | --policy DIR | --pretrained]
        [--num_envs 512] [--rounds 2] [--seconds 10] [--epochs 10]

While training, the estimator regresses the simulator's velocity on rollouts in
which the actor sees that velocity, at G < 1. Deployed, the actor acts on the
estimate at G = 1: another state distribution, on which the training-time
estimate is biased (docs/training_log.md, session 5). This script rolls the
policy out as it is deployed (play.py's conditions, the task's command
sampling), regresses the estimator on the simulator's velocity over those
rollouts (the paper's supervised regression, separate from PPO), and repeats on
the aggregated data, so that later rounds see the states the fitted estimator
leads to. The actor and critic are not touched. The checkpoint is saved with the
fitted estimator in a new run folder `<RUN>_estimator/`, next to RUN, for
play.py, evaluate.py and the export. An exported policy (`--policy`, or
`--pretrained` for the shipped one) is refitted into a new export,
logs/<experiment>/<date_time>_export_estimator/, for `--policy`.
"""

import math
import shutil
import sys
from pathlib import Path

import torch
from tqdm import tqdm

from legged_gym.envs import task_registry
from legged_gym.learning.estimator import regress, velocity_error
from legged_gym.evaluation.policies import (EnvSettings, PolicySource, add_policy_args, deployment_runner,
                                          from_command_line, load_exported, load_runner)
from legged_gym.utils import cli
from legged_gym.utils.errors import ConfigError
from legged_gym.deploy.export import export_policy
from legged_gym.utils.runs import LOG_ROOT, fresh_dir, new_run_dir, resolve_device

BATCH = 4096  # samples per regression step
STRIDE = 4  # keep every 4th policy step: neighbouring histories overlap in 10 of 11 frames


def parse_args(argv=None):
    p = cli.parser(__doc__.split("\n")[0])
    p.add_argument("--log_root", default=str(LOG_ROOT))
    p.add_argument("--rounds", type=int, default=2, help="collect-and-fit rounds")
    p.add_argument("--seconds", type=float, default=10.0, help="simulated seconds collected per round")
    p.add_argument("--epochs", type=int, default=10, help="passes over the aggregated data per round")
    p.add_argument("--learning_rate", type=float, default=3e-4, help="Adam's, cosine-decayed over each round")
    add_policy_args(p)
    args = p.parse_args(argv)
    if args.num_envs is None:
        args.num_envs = 512
    if args.seed is None:
        args.seed = 1
    for name in ("rounds", "epochs"):
        if getattr(args, name) < 1:
            p.error(f"--{name} must be at least 1")
    if args.seconds <= 0 or args.learning_rate <= 0:
        p.error("--seconds and --learning_rate must be positive")
    return args


def collect(env, policy, seconds: float):
    """Histories and simulator velocities along the deployed policy's own rollouts."""
    obs = env.get_observations()
    history, target = [], []
    steps = int(round(seconds / env.step_dt))
    for step in tqdm(range(steps), desc=f"collect, {env.num_envs} robots", unit="step", disable=None, leave=False):
        with torch.no_grad():
            obs, _, _, _ = env.step(policy(obs))
        if step % STRIDE == 0:
            history.append(obs["estimator_history"].clone())
            target.append(obs["estimator_target"].clone())
    return torch.cat(history), torch.cat(target)


def describe(actor, history, target) -> str:
    error = velocity_error(actor, history, target)
    fast = target[:, 0] > 1.0
    bias = f", vx bias above 1 m/s {error[fast, 0].mean():+.3f}" if fast.any() else ""
    return f"|v_est - v| {error.norm(dim=1).mean():.3f} m/s, vx bias {error[:, 0].mean():+.3f}{bias}"


def fit(actor, history, target, epochs: int, lr: float, mixed_precision: bool) -> float:
    optimizer = torch.optim.Adam(actor.estimator.parameters(), lr=lr)
    mini_batches = max(history.shape[0] // BATCH, 1)
    for epoch in tqdm(range(epochs), desc="fit", unit="epoch", disable=None, leave=False):
        for group in optimizer.param_groups:
            group["lr"] = lr * 0.5 * (1 + math.cos(math.pi * epoch / epochs))
        loss = regress(actor, optimizer, history, target, 1, mini_batches, mixed_precision)
    return loss


def load_export(source: PolicySource, settings: EnvSettings):
    """Env at deployment conditions and a runner whose actor holds an export's networks (critic untrained)."""
    env, exported = load_exported(source, settings)
    train_cfg = task_registry.get_train_cfg(env.cfg.name)
    settings.apply(task_registry.get_env_cfg(env.cfg.name), train_cfg)  # load_exported set the env's
    runner = deployment_runner(env, train_cfg, resolve_device(settings.rl_device))
    if not load_export_weights(runner.alg._raw_actor, exported.graph):
        raise ConfigError(f"The export in {source.export} does not fit the networks of task '{env.cfg.name}'; "
                          "export it again with play.py from a run of this task.")
    return env, runner, source.export


def load_export_weights(actor, graph) -> bool:
    """Copy an export's estimator and actor weights into `actor`; False if they do not fit."""
    try:
        missing, unexpected = actor.load_state_dict(graph.state_dict(), strict=False)
    except RuntimeError:  # size mismatch
        return False
    return not unexpected and all(key.startswith("distribution.") for key in missing)  # the action noise is not exported


def save(runner, source: Path) -> Path:
    """The source checkpoint with the fitted estimator, in a new folder beside its run."""
    out = fresh_dir(source.parent.with_name(f"{source.parent.name}_estimator"))
    checkpoint = torch.load(source, map_location="cpu", weights_only=False)
    for key, value in runner.alg._raw_actor.estimator.state_dict().items():
        checkpoint["actor_state_dict"][f"estimator.{key}"] = value.cpu()
    torch.save(checkpoint, out / source.name)
    for name in ("env.yaml", "train.yaml"):
        if (source.parent / name).is_file():
            shutil.copy(source.parent / name, out / name)
    return out / source.name


def save_export(env, runner, args) -> Path:
    """A new export with the fitted estimator, in a fresh run folder of the experiment."""
    experiment = args.experiment_name or env.cfg.name
    return export_policy(runner.alg._raw_actor, env, new_run_dir(args.log_root, experiment, "export_estimator"))


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        policy_source, settings = from_command_line(args)
        load_from = load_export if policy_source.export is not None else load_runner
        env, runner, source = load_from(policy_source, settings)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    actor, policy = runner.alg._raw_actor, runner.get_inference_policy(runner.device)
    mixed_precision = runner.alg.use_mixed_precision
    print(f"Fitting the estimator of {source} on {env.num_envs} robots at deployment conditions")
    histories, targets = [], []
    for k in range(1, args.rounds + 1):
        history, target = collect(env, policy, args.seconds)
        print(f"round {k}: on its own rollouts, {describe(actor, history, target)}")
        histories.append(history)
        targets.append(target)
        history, target = torch.cat(histories), torch.cat(targets)
        loss = fit(actor, history, target, args.epochs, args.learning_rate, mixed_precision)
        print(f"round {k}: fitted on {history.shape[0]} samples, MSE {loss:.4f}")
    history, target = collect(env, policy, args.seconds)
    print(f"fitted: on its own rollouts, {describe(actor, history, target)}")
    print(f"Saved {save_export(env, runner, args) if policy_source.export is not None else save(runner, source)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
