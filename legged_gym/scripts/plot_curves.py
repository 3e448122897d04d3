"""Learning curves of a training run as one PNG: mean reward, tracking reward, G(t), base height, standing.

    python legged_gym/scripts/plot_curves.py logs/go2_sata/<run> --out docs/training_curves.png

Reads the run's TensorBoard events; the x axis is the PPO iteration.
"""

import argparse
import sys
from pathlib import Path

PANELS = [("Train/mean_reward", "mean episode reward"),
          ("Episode/rew_tracking_x", "tracking-x reward per second of episode"),
          ("Growth/G", "growth G(t)"),
          ("Metrics/base_height", "mean base height above terrain [m]"),
          ("Metrics/standing_fraction", "fraction of robots standing (base > 0.2 m)")]


def read_scalars(run: Path) -> dict:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator
    events = EventAccumulator(str(run), size_guidance={"scalars": 0})
    events.Reload()
    tags = events.Tags()["scalars"]
    return {tag: ([s.step for s in events.Scalars(tag)], [s.value for s in events.Scalars(tag)])
            for tag, _ in PANELS if tag in tags}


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
    p.add_argument("run", help="a run folder with TensorBoard events")
    p.add_argument("--out", default="training_curves.png")
    args = p.parse_args(argv)
    run = Path(args.run)
    if not any(run.glob("events.out.tfevents.*")):
        print(f"error: {run} has no TensorBoard events; pass a run folder under logs/<experiment>/.", file=sys.stderr)
        return 2
    curves = read_scalars(run)
    if not curves:
        print(f"error: {run}'s events hold none of {', '.join(t for t, _ in PANELS)}.", file=sys.stderr)
        return 2
    plot(curves, Path(args.out), run.name)
    print(f"Curves: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
