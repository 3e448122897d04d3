"""The readiness matrix of one exported policy before a real run: deploy_go2.py over DDS, as on the robot, at each
actuation latency x command, on the project's stand-in of the Go2 as built and on Unitree's simulator.

    python legged_gym/scripts/readiness.py --pretrained go2_sata_robot --unitree_mujoco ~/unitree_mujoco
    python legged_gym/scripts/readiness.py --policy logs/.../exported --latencies 0 20 --commands 1,0,0

Each cell is one lockstep rehearsal (go2_dds_sim.py or unitree_mujoco_sim.py with --lockstep --latency_ms, and
deploy_go2.py --lockstep): 10 s at the command from lying, each lowcmd applied that many milliseconds late with
its kp and kd terms on the joint state of that moment. Lockstep: a slow or busy machine gives the same table, only
later. It prints one markdown table per world (walks / falls at / trips at and the check; the settled mean of the
commanded component over 4-9 s and its error), the verdict, the wall clock and CPU it took, and, last, one
machine-readable line ("readiness: " and JSON). Exit status 0 when ready (every cell up to 20 ms walks with no
trigger, within 0.2 m/s at the vx commands), 1 when not; docs/readiness.md says how to read it.
`--profile <file>` runs every cell on the Go2 a robot profile describes (identify_go2.py): its joints and motor
strength in both worlds; the latency is still each cell's.
"""

import argparse
import os
import sys
import time
from pathlib import Path

from legged_gym.deploy.profile import load_profile
from legged_gym.deploy.readiness import (COMMANDS, LATENCIES_MS, REQUIRED_MS, SECONDS, Stopwatch, command_label,
                                         last_line, matrix, table, verdict)
from legged_gym.deploy.unitree_sim import unitree_scene
from legged_gym.utils import cli
from legged_gym.utils.cli import parse_command
from legged_gym.utils.errors import ConfigError


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    cli.add_export_source(p, "an exported policy folder (with deploy.json)")
    p.add_argument("--unitree_mujoco", type=Path, default=None,
                   help="a unitreerobotics/unitree_mujoco checkout: its simulator as a second world")
    p.add_argument("--no_stand_in", action="store_true", help="Unitree's simulator only, not go2_dds_sim.py's world")
    p.add_argument("--latencies", type=float, nargs="+", default=list(LATENCIES_MS), metavar="MS")
    p.add_argument("--commands", type=parse_command, nargs="+", default=[list(c) for c in COMMANDS],
                   metavar="VX,VY,YAW", help="each with one component set")
    p.add_argument("--seconds", type=float, default=SECONDS, help="of policy per cell (simulated)")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="cells at a time (default: the cores)")
    p.add_argument("--profile", type=Path, help="a robot profile (identify_go2.py): every cell on that Go2")
    p.add_argument("--out", type=Path, default=None, help="also write the tables, with this command, to this file")
    args = p.parse_args(argv)
    if any(sum(c != 0 for c in cmd) != 1 for cmd in args.commands):
        p.error("each --commands entry sets one component, e.g. 1,0,0 or 0,0,-1: a cell tracks that one")
    if min(args.latencies) < 0 or args.jobs < 1:
        p.error("--latencies are delays (0 or more) and --jobs at least 1")
    if args.no_stand_in and args.unitree_mujoco is None:
        p.error("--no_stand_in leaves no world: give --unitree_mujoco as well")
    return args


def report(export_dir: Path, cells, stopwatch: Stopwatch, profile=None) -> str:
    ready, failing = verdict(cells)
    on = f" on the Go2 of {profile}" if profile else ""
    lines = [f"# Readiness: {export_dir.name}{on}", "", table(cells)]
    if ready:
        lines.append(f"Ready: every cell up to {REQUIRED_MS} ms walks with no trigger, within the vx tolerance.")
    elif not failing:
        lines.append(f"Not ready: no cell up to {REQUIRED_MS} ms, where the requirement lies.")
    else:
        lines.append(f"Not ready: {len(failing)} cell{'s' * (len(failing) > 1)} up to {REQUIRED_MS} ms fail: "
                     + "; ".join(f"{c.world} {c.latency_ms:g} ms {command_label(c.command)}" for c in failing))
    return "\n".join([*lines, "", stopwatch.line(len(cells))])


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        export_dir = cli.export_dir(args)
        if not (export_dir / "deploy.json").is_file():
            raise ConfigError(f"{export_dir} has no deploy.json: give an exported policy folder (play.py exports one).")
        profile = load_profile(args.profile) if args.profile else None  # a wrong file fails here, not in every cell
        if args.unitree_mujoco is not None:
            unitree_scene(args.unitree_mujoco, profile)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    worlds = ([] if args.no_stand_in else ["robot"]) + (["unitree"] if args.unitree_mujoco else [])
    stopwatch = Stopwatch()
    cells = matrix(export_dir, worlds, args.latencies, [tuple(c) for c in args.commands], args.seconds, args.jobs,
                   args.unitree_mujoco, args.profile)
    text = report(export_dir, cells, stopwatch, args.profile)
    print(text, flush=True)
    if args.out is not None:
        command = " ".join(sys.argv[1:] if argv is None else argv)
        made = f"Made {time.strftime('%Y-%m-%d')} by `python legged_gym/scripts/readiness.py {command}`"
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text.replace("\n", f"\n\n{made}\n", 1) + "\n")
    line = last_line(export_dir.name, cells)
    print(line, flush=True)
    return 0 if verdict(cells)[0] else 1


if __name__ == "__main__":
    sys.exit(main())
