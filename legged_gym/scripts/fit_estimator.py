"""Fit a trained policy's velocity estimator at deployment conditions: the recipe's last stage.

    python legged_gym/scripts/fit_estimator.py --task=go2_sata --load_run RUN [--checkpoint N]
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
play.py, evaluate.py and the export.
"""

import math
import shutil
import sys
from pathlib import Path

import torch

from legged_gym.learning.estimator import regress, velocity_error
from legged_gym.scripts.play import load_runner
from legged_gym.scripts.train import LOG_ROOT
from legged_gym.utils import cli
from legged_gym.utils.config import ConfigError
from legged_gym.utils.runs import fresh_dir

BATCH = 4096  # samples per regression step
STRIDE = 4  # keep every 4th policy step: neighbouring histories overlap in 10 of 11 frames


def parse_args(argv=None):
    p = cli.parser(__doc__.split("\n")[0])
    p.add_argument("--log_root", default=str(LOG_ROOT))
    p.add_argument("--rounds", type=int, default=2, help="collect-and-fit rounds")
    p.add_argument("--seconds", type=float, default=10.0, help="simulated seconds collected per round")
    p.add_argument("--epochs", type=int, default=10, help="passes over the aggregated data per round")
    p.add_argument("--learning_rate", type=float, default=3e-4, help="Adam's, cosine-decayed over each round")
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
    for step in range(int(round(seconds / env.step_dt))):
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
    for epoch in range(epochs):
        for group in optimizer.param_groups:
            group["lr"] = lr * 0.5 * (1 + math.cos(math.pi * epoch / epochs))
        loss = regress(actor, optimizer, history, target, 1, mini_batches, mixed_precision)
    return loss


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


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        env, runner, source = load_runner(args)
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
    print(f"Saved {save(runner, source)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
