"""A progress bar for the commands that run longer than a few seconds: on stderr, and only when stderr is a
terminal, so that logs, pipes and CI stay as they were."""

from tqdm import tqdm


def progress(total: float, desc: str, unit: str = "s") -> tqdm:
    """`bar.update(x)` as the work advances; `total` in `unit`s (simulated seconds by default)."""
    return tqdm(total=total, desc=desc, unit=unit, disable=None, leave=False, dynamic_ncols=True,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} {unit} [{elapsed}<{remaining}]")
