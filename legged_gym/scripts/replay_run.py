"""Replay a robot-side run log in MuJoCo and print the robot beside the simulation: that run's sim-to-real gap.

    python legged_gym/scripts/replay_run.py logs/runs/<time>_<task>.mcap [--world robot|training]

Runs the export the log names from the log's first reading, through its modes
and commands tick for tick, and prints a markdown table (tracking error, mean
|tau|, peak joint speed over its limit, tipping, foot contact where the log has
foot forces, the log's safety events) to paste into an issue
(legged_gym/deploy/replay.py).
"""

import argparse
import sys
from pathlib import Path

from legged_gym.deploy.replay import replay_table
from legged_gym.deploy.sim2sim import WORLDS
from legged_gym.deploy.run_log import open_run
from legged_gym.utils.errors import ConfigError


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("log", type=Path, help="a run log (.mcap)")
    p.add_argument("--world", choices=WORLDS, default="robot",
                   help="the simulation's world (default: the Go2 as built)")
    p.add_argument("--policy", help="the export folder, if not the one the log names")
    args = p.parse_args(argv)
    try:
        log, export_dir = open_run(args.log, args.policy)
        print(replay_table(log, export_dir, args.world))
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
