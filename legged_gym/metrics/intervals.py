"""The 95 % confidence interval of a mean over robots, which every figure of the evaluation protocol is."""

from typing import Optional

import numpy as np

Z_95 = 1.959964  # the normal distribution's two-sided 95 % quantile


def half_width_95(samples: np.ndarray, strata: Optional[np.ndarray] = None) -> float:
    """Half-width of the 95 % interval of the mean of `samples`, one per robot (normal approximation: the
    protocol's means are over hundreds of robots). `strata` labels robots whose conditions were set, not drawn
    (a command, a tile of a fixed ground): the interval is then that of a stratified sample, the spread within
    each stratum only, since a rerun with other robots keeps every stratum. Each stratum needs two robots."""
    samples = np.asarray(samples, dtype=np.float64).ravel()
    strata = np.zeros(len(samples), dtype=np.int64) if strata is None else np.asarray(strata).ravel()
    _, label, counts = np.unique(strata, return_inverse=True, return_counts=True)
    if counts.min() < 2:
        return float("nan")
    means = np.bincount(label, samples) / counts
    within = np.bincount(label, (samples - means[label]) ** 2) / (counts - 1)  # each stratum's sample variance
    return float(Z_95 * np.sqrt((counts * within).sum()) / len(samples))
