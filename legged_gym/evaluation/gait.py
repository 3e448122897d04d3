"""Gait analysis from foot contacts: what tells a coherent gait from shifting the feet on three legs.

Contacts come from MuJoCo's per-body external force on each foot (vertical
component above 1 N). From a (steps, 4) contact timeline of one robot:

- duty factor per leg: the share of time the foot is on the ground (a trot about
  0.5 each; standing 1; shuffling on three-leg support about 0.75);
- diagonal synchrony per diagonal pair (FL+RR, FR+RL): the share of time both
  feet of the pair are in the same state (a trot: near 1);
- pair alternation: the share of time the two diagonals are in opposite states
  while the feet of each agree (a trot: high; a walk or a shuffle: low);
- duty spread: the largest minus the smallest duty factor (asymmetry across legs);
- three-leg support: the share of time exactly three feet are on the ground (a trot: near 0;
  shifting the feet on three legs: near 1);
- steps per second: touchdowns over all feet per second.
Lifts and touches shorter than 20 ms are removed first (contact chatter).
"""

import numpy as np

from legged_gym.robots.go2 import FEET

DIAGONALS = ((0, 3), (1, 2))  # FL+RR, FR+RL in FEET order
CONTACT_N = 1.0


def foot_contacts(env) -> np.ndarray:
    """(num_envs, 4) bool: each foot of each robot on the ground now."""
    ids = [env.sim.model.body(f).id for f in FEET]
    return env.sim.contact_forces()[:, ids, 2] > CONTACT_N


def debounce(contacts: np.ndarray, dt: float, min_phase_s: float) -> np.ndarray:
    """Contacts with lifts, then touches, shorter than `min_phase_s` removed (a foot bouncing in stance at
    200 Hz is still in stance); runs at either end of the timeline are kept."""
    c = np.asarray(contacts, dtype=bool).copy()
    shortest = max(int(round(min_phase_s / dt)), 1)
    for state in (False, True):
        for column in c.T:
            edges = np.flatnonzero(np.diff(np.r_[-1, column.astype(np.int8), -1]))
            for start, stop in zip(edges[:-1], edges[1:]):
                if column[start] == state and stop - start < shortest and start > 0 and stop < len(column):
                    column[start:stop] = not state
    return c


def gait_figures(contacts: np.ndarray, dt: float, min_phase_s: float = 0.02) -> dict:
    """Gait numbers of one robot's (steps, 4) contact timeline sampled every `dt` seconds, after removing
    lifts and touches shorter than `min_phase_s`."""
    c = debounce(contacts, dt, min_phase_s)
    duty = c.mean(0)
    sync = [float((c[:, a] == c[:, b]).mean()) for a, b in DIAGONALS]
    (a1, b1), (a2, b2) = DIAGONALS
    pairs_agree = (c[:, a1] == c[:, b1]) & (c[:, a2] == c[:, b2])
    alternation = float((pairs_agree & (c[:, a1] != c[:, a2])).mean())
    touchdowns = (c[1:] & ~c[:-1]).sum()
    return {"duty": duty.tolist(), "diagonal_sync": sync, "alternation": alternation,
            "duty_spread": float(duty.max() - duty.min()), "three_leg": float((c.sum(1) == 3).mean()),
            "steps_per_s": float(touchdowns / max((len(c) - 1) * dt, 1e-9))}


def coherent(figures: dict, sync: float = 0.8, alternation: float = 0.5, spread: float = 0.2) -> bool:
    """A coherent trot-like gait: both diagonals in step, alternating, legs alike (thresholds stated)."""
    return (min(figures["diagonal_sync"]) >= sync and figures["alternation"] >= alternation
            and figures["duty_spread"] <= spread)


def plot_timeline(contacts: np.ndarray, dt: float, path, title: str = "") -> None:
    """The contact timeline as one bar per foot (dark: on the ground)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from pathlib import Path
    c = debounce(contacts, dt, 0.02)
    fig, ax = plt.subplots(figsize=(10, 2.4))
    ax.imshow(c.T, aspect="auto", cmap="Greys", interpolation="nearest", extent=(0, len(c) * dt, 3.5, -0.5))
    ax.set_yticks(range(4), [f.split("_")[0] for f in FEET])
    ax.set_xlabel("time [s]")
    f = gait_figures(c, dt)
    ax.set_title(f"{title} duty {np.round(f['duty'], 2).tolist()}, diagonal sync "
                 f"{np.round(f['diagonal_sync'], 2).tolist()}, alternation {f['alternation']:.2f}", fontsize=9)
    fig.tight_layout()
    tmp = Path(path).with_name(f".{Path(path).stem}.part.png")
    fig.savefig(tmp, dpi=90)
    plt.close(fig)
    tmp.replace(path)
