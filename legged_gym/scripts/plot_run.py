"""Figures of a robot-side run log (deploy_go2.py writes one per run): one PNG.

    python legged_gym/scripts/plot_run.py logs/runs/<time>_<task>.mcap [--out run.png]

Commanded against estimated velocity, joint torques against their bounds, joint
speeds against their Hill limits, the loop period's histogram with its late
ticks, and the run's events on the time axis (legged_gym/deploy/run_figures.py).
The export is the one the log names (its folder); `--policy` gives another.
"""

import argparse
import sys
from pathlib import Path

from legged_gym.deploy.run_figures import plot_run
from legged_gym.deploy.run_log import open_run
from legged_gym.deploy.spec import load_spec
from legged_gym.utils.errors import ConfigError


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("log", type=Path, help="a run log (.mcap)")
    p.add_argument("--out", type=Path, help="the PNG (default: beside the log, <log>.png)")
    p.add_argument("--policy", help="the export folder, if not the one the log names")
    args = p.parse_args(argv)
    try:
        log, export_dir = open_run(args.log, args.policy)
        out = plot_run(log, load_spec(export_dir), args.out or args.log.with_suffix(".png"))
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(f"{out}: {len(log.ticks)} ticks, {len(log.events)} events{'' if log.complete else ', log cut short'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
