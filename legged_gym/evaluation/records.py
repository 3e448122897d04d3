"""A run's checkpoint evaluations: one row per `evaluate.py --record`, in `evaluations.csv` beside its
TensorBoard events, so that learning curves can draw the protocol's figures over iterations
(`plot_curves.py --panels ...,Eval/rough_vx_err`). Lines starting with '#' are comments (where a row came from)."""

import csv
from pathlib import Path

FILE = "evaluations.csv"
FIGURES = ("flat_vx_err", "rough_vx_err", "fall_rate", "stand_up_s", "yaw_err")
FIELDS = ("iteration", *FIGURES, "latency_ms", "robots", "velocity", "cpu")


def append(run_dir: Path, iteration: int, figures: dict, conditions: dict) -> Path:
    """Add one evaluation of the run's checkpoint `iteration` (`conditions`: latency_ms, robots, velocity, cpu)."""
    path = Path(run_dir) / FILE
    new = not path.is_file()
    with path.open("a", newline="") as f:
        writer = csv.DictWriter(f, FIELDS)
        if new:
            writer.writeheader()
        writer.writerow({"iteration": iteration, **{k: f"{figures[k]:.4f}" for k in FIGURES}, **conditions})
    return path


def read(run_dir: Path) -> list[dict]:
    path = Path(run_dir) / FILE
    if not path.is_file():
        return []
    with path.open(newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def as_scalars(run_dir: Path, latency_ms: float = 0.0) -> dict:
    """tag "Eval/<figure>" -> {iteration: value}: the protocol's rows (randomized robots) at `latency_ms`; a
    later row of an iteration wins."""
    scalars = {}
    for row in read(run_dir):
        if float(row["latency_ms"]) == latency_ms and row["robots"] == "randomized":
            for key in FIGURES:
                scalars.setdefault(f"Eval/{key}", {})[int(row["iteration"])] = float(row[key])
    return scalars
