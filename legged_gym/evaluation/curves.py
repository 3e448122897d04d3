"""Learning curves from a run's TensorBoard events, one line per run on shared panels."""

from pathlib import Path

from legged_gym.evaluation import records

PANELS = [("Train/mean_reward", "mean episode reward"),
          ("Episode/rew_tracking_x", "tracking-x reward per second of episode"),
          ("Growth/G", "growth G(t)"),
          ("Metrics/base_height", "mean base height above terrain [m]"),
          ("Metrics/standing_fraction", "fraction of robots standing (base > 0.2 m)")]
LABELS = dict(PANELS, **{"Policy/mean_std": "action std (the policy's Gaussian)",
                         "Loss/entropy_coef": "entropy coefficient",
                         **{f"Eval/{k}": f"protocol: {k} (evaluate.py --record)" for k in records.FIGURES}})


def panels_of(tags: str) -> list:
    """`--panels` (comma-separated TensorBoard tags, or Eval/<figure> from evaluations.csv) as (tag, title)."""
    return [(tag, LABELS.get(tag, tag)) for tag in tags.split(",") if tag]


def has_events(run: Path) -> bool:
    return any(Path(run).glob("events.out.tfevents.*"))


def read_scalars(runs: list, tags=tuple(t for t, _ in PANELS)) -> dict:
    """tag -> (iterations, values) over the folders of one run in order (a run resumed with --resume
    continues in a new folder); a later folder overwrites the iterations it repeats. Scalars some writers
    store as tensor events are read too. Eval/<figure> tags come from the folders' evaluations.csv."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator
    from tensorboard.util.tensor_util import make_ndarray
    merged = {}
    for run in runs:
        events = EventAccumulator(str(run), size_guidance={"scalars": 0, "tensors": 0})
        events.Reload()
        present = events.Tags()
        for tag in tags:
            if tag in present["scalars"]:
                merged.setdefault(tag, {}).update((s.step, s.value) for s in events.Scalars(tag))
            if tag in present["tensors"]:
                merged.setdefault(tag, {}).update((t.step, float(make_ndarray(t.tensor_proto)))
                                                  for t in events.Tensors(tag))
        for tag, points in records.as_scalars(run).items():
            if tag in tags:
                merged.setdefault(tag, {}).update(points)
    return {tag: tuple(map(list, zip(*sorted(points.items())))) for tag, points in merged.items()}


def samples_per_iteration(run: Path) -> int:
    """Environment steps a PPO iteration of the run collects: robots x steps per rollout (its env.yaml and
    train.yaml)."""
    import yaml
    env, train = (yaml.safe_load((Path(run) / name).read_text()) for name in ("env.yaml", "train.yaml"))
    return env["env"]["num_envs"] * train["runner"]["num_steps_per_env"]


def over_env_steps(curves: dict, samples: int) -> dict:
    """`read_scalars`' curves with millions of environment steps (after each iteration) as their x."""
    return {tag: ([(i + 1) * samples / 1e6 for i in x], y) for tag, (x, y) in curves.items()}


def plot(curves_by_run: dict, out: Path, title: str, panels=PANELS, xlabel: str = "iteration") -> None:
    """One panel per tag, one line per run (`{label: read_scalars(...)}`); a legend when there are several."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(panels), figsize=(4 * len(panels), 3.2), squeeze=False)
    axes = axes[0]
    for ax, (tag, label) in zip(axes, panels):
        for run, curves in curves_by_run.items():
            if tag in curves:
                iterations, values = curves[tag]
                ax.plot(iterations, values, label=run, lw=1.0, marker="o" if tag.startswith("Eval/") else None, ms=3)
        ax.set_title(label, fontsize=10)
        ax.set_xlabel(xlabel)
        ax.grid(alpha=0.3)
    if len(curves_by_run) > 1:
        axes[0].legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    tmp = Path(out).with_name(f".{Path(out).stem}.part.png")
    fig.savefig(tmp, dpi=90)
    plt.close(fig)
    tmp.replace(out)
