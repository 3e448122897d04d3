"""Learning curves of training runs as one PNG: mean reward, tracking reward, G(t), base height, standing.

    python legged_gym/scripts/plot_curves.py logs/go2_sata/<run> [<resumed run> ...] --out curves.png
    python legged_gym/scripts/plot_curves.py sata=logs/go2_sata/<run> no_growth=logs/go2_sata_no_growth/<a>,<b> --out cmp.png

Reads the runs' TensorBoard events; the x axis is the PPO iteration. A run
resumed with --resume lives in a new folder that continues the iteration
count: pass the folders in order and they are drawn as one curve (where
iterations overlap, the later folder wins). `label=folder[,folder...]`
arguments draw one labelled curve each, on the same panels. `--panels` names
other tags, e.g. the action std against the protocol's rough-ground error from
each folder's evaluations.csv (`evaluate.py --record`):

    python legged_gym/scripts/plot_curves.py a=<run> b=<run> --panels Policy/mean_std,Eval/rough_vx_err --out std.png

`--x env_steps` draws them over millions of environment steps (iterations x robots x steps per rollout, from
each run's env.yaml and train.yaml), for runs that collect different amounts an iteration.
"""

import argparse
import sys
from pathlib import Path

from legged_gym.evaluation.curves import (PANELS, has_events, over_env_steps, panels_of, plot, read_scalars,
                                          samples_per_iteration)
from legged_gym.utils import cli
from legged_gym.utils.errors import ConfigError


def runs_by_label(args: list[str]) -> dict:
    """{label: [folders]}: labelled arguments each make a curve; unlabelled ones together make one."""
    labelled = [a for a in args if "=" in a]
    if labelled and len(labelled) != len(args):
        raise ConfigError("label every run (label=folder[,folder]) or none of them.")
    if not labelled:
        return {" + ".join(Path(a).name for a in args): [Path(a) for a in args]}
    return {label: [Path(f) for f in folders.split(",")] for label, folders in cli.labelled(labelled, "a run").items()}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("runs", nargs="+", help="run folders with TensorBoard events, or label=folder[,folder]")
    p.add_argument("--out", default="training_curves.png")
    p.add_argument("--panels", help="comma-separated tags to draw instead of the default five, e.g. "
                                    "Policy/mean_std,Eval/rough_vx_err (Eval/: the runs' evaluations.csv)")
    p.add_argument("--x", choices=("iteration", "env_steps"), default="iteration", help="the x axis")
    args = p.parse_args(argv)
    try:
        groups = runs_by_label(args.runs)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    for run in (r for folders in groups.values() for r in folders):
        if not has_events(run):
            print(f"error: {run} has no TensorBoard events; pass run folders under logs/<experiment>/.", file=sys.stderr)
            return 2
    panels = panels_of(args.panels) if args.panels else PANELS
    curves = {label: read_scalars(folders, [t for t, _ in panels]) for label, folders in groups.items()}
    if not any(curves.values()):
        print(f"error: the events hold none of {', '.join(t for t, _ in panels)}.", file=sys.stderr)
        return 2
    xlabel = "iteration"
    if args.x == "env_steps":
        try:
            curves = {label: over_env_steps(c, samples_per_iteration(groups[label][0])) for label, c in curves.items()}
        except OSError as err:
            print(f"error: --x env_steps reads each run's env.yaml and train.yaml: {err}", file=sys.stderr)
            return 2
        xlabel = "environment steps [millions]"
    plot(curves, Path(args.out), " vs ".join(groups) if len(groups) > 1 else next(iter(groups)), panels, xlabel)
    print(f"Curves: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
