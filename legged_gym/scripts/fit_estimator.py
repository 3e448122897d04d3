"""Fit a trained policy's velocity estimator at deployment conditions: the recipe's last stage.

    python legged_gym/scripts/fit_estimator.py --task=go2_sata [--load_run RUN [--checkpoint N] | --policy DIR | --pretrained]
        [--num_envs 512] [--rounds 2] [--seconds 10] [--epochs 10]

While training, the estimator regresses the simulator's velocity on rollouts in
which the actor sees that velocity, at G < 1. Deployed, the actor acts on the
estimate at G = 1: another state distribution, on which the training-time
estimate is biased (docs/training.md). This script rolls the
policy out as it is deployed (play.py's conditions, the task's command
sampling), regresses the estimator on the simulator's velocity over those
rollouts (the paper's supervised regression, separate from PPO), and repeats on
the aggregated data, so that later rounds see the states the fitted estimator
leads to. A policy trained with actuation latency is rolled out with the range
it was trained for (a robot has it; the gait, and so the estimate, change with
it). The actor and critic are not touched. The checkpoint is saved with the
fitted estimator in a new run folder `<RUN>_estimator/`, next to RUN, for
play.py, evaluate.py and the export. An exported policy (`--policy`, or
`--pretrained` for the shipped one) is refitted into a new export,
logs/<experiment>/<date_time>_export_estimator/, for `--policy`.
"""

import sys
from pathlib import Path

import torch

from legged_gym.deploy.export import export_policy
from legged_gym.evaluation.estimator_fit import collect, describe, fit, load_export, save
from legged_gym.evaluation.policies import add_policy_args, from_command_line, load_runner
from legged_gym.utils import cli
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.runs import LOG_ROOT, new_run_dir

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


def save_export(env, runner, args) -> Path:
    """A new export with the fitted estimator, in a fresh run folder of the experiment."""
    experiment = args.experiment_name or env.cfg.name
    return export_policy(runner.alg._raw_actor, env, new_run_dir(args.log_root, experiment, "export_estimator"))


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        policy_source, settings = from_command_line(args)
        if policy_source.export is not None:
            env, runner, source = load_export(policy_source, settings)
        else:
            env, runner, source = load_runner(policy_source, settings, trained_latency=True)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    actor, policy = runner.alg._raw_actor, runner.get_inference_policy(runner.device)
    mixed_precision = runner.alg.use_mixed_precision
    lo, hi = (d * env.cfg.sim.dt * 1e3 for d in env.latency_range)
    print(f"Fitting the estimator of {source} on {env.num_envs} robots at deployment conditions, "
          f"{lo:g}-{hi:g} ms of actuation latency")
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
