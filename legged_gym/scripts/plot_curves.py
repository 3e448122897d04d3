"""Learning curves of a training run as one PNG: mean reward, tracking reward, G(t), base height, standing.

    python legged_gym/scripts/plot_curves.py logs/go2_sata/<run> [<resumed run> ...] --out docs/training_curves.png

Reads the runs' TensorBoard events; the x axis is the PPO iteration. A run
resumed with --resume lives in a new folder that continues the iteration
count: pass the folders in order and they are drawn as one curve (where
iterations overlap, the later folder wins).
"""

import argparse
import sys
from pathlib import Path

PANELS = [("Train/mean_reward", "mean episode reward"),
          ("Episode/rew_tracking_x", "tracking-x reward per second of episode"),
          ("Growth/G", "growth G(t)"),
          ("Metrics/base_height", "mean base height above terrain [m]"),
          ("Metrics/standing_fraction", "fraction of robots standing (base > 0.2 m)")]


def read_scalars(runs: list) -> dict:
    """tag -> (iterations, values) over the runs in order; a later run overwrites the iterations it repeats."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator
    merged = {}
    for run in runs:
        events = EventAccumulator(str(run), size_guidance={"scalars": 0})
        events.Reload()
        tags = events.Tags()["scalars"]
        for tag, _ in PANELS:
            if tag in tags:
                merged.setdefault(tag, {}).update((s.step, s.value) for s in events.Scalars(tag))
    return {tag: tuple(map(list, zip(*sorted(points.items())))) for tag, points in merged.items()}


def plot(curves: dict, out: Path, title: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(PANELS), figsize=(4 * len(PANELS), 3.2))
    for ax, (tag, label) in zip(axes, PANELS):
        if tag in curves:
            ax.plot(*curves[tag])
        ax.set_title(label, fontsize=10)
        ax.set_xlabel("iteration")
        ax.grid(alpha=0.3)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("runs", nargs="+", help="run folders with TensorBoard events, a resumed run's folders in order")
    p.add_argument("--out", default="training_curves.png")
    args = p.parse_args(argv)
    runs = [Path(r) for r in args.runs]
    for run in runs:
        if not any(run.glob("events.out.tfevents.*")):
            print(f"error: {run} has no TensorBoard events; pass run folders under logs/<experiment>/.", file=sys.stderr)
            return 2
    curves = read_scalars(runs)
    if not curves:
        print(f"error: the events hold none of {', '.join(t for t, _ in PANELS)}.", file=sys.stderr)
        return 2
    plot(curves, Path(args.out), " + ".join(run.name for run in runs))
    print(f"Curves: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
