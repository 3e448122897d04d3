"""The readiness matrix: one exported policy through deploy_go2 and DDS, as on the robot, at each actuation
latency x command, on each stand-in world; one markdown table per world and a verdict.

A cell is one lockstep rehearsal (`rehearsal.rehearse`: the stand-in and deploy_go2 as two processes), the stand-in
applying each lowcmd `latency_ms` late with its kp and kd terms on the joint state of the moment applied, as a
motor driver does. Lockstep makes a cell's figures independent of the machine's speed and load, so cells run
concurrently (`jobs`), each on a DDS domain of its own. The worlds: "robot", the project's stand-in of the Go2 as
built (go2_dds_sim: mechanical stops, Unitree's joints and feet, the motors' torque-speed envelope), and "unitree",
Unitree's own simulator and bridge (a checkout of unitreerobotics/unitree_mujoco).

A cell walks (no fall, no trigger), falls (when), or trips deploy_go2's safety layer (when, which check); its
tracking is the mean of the commanded component (vx, vy or the yaw rate) over dds_sim.SETTLED_S, up to a fall.
Ready: every cell up to REQUIRED_MS walks with no trigger, within VX_TOLERANCE of the command at the vx commands.
"""

import json
import math
import os
import platform
import queue
import resource
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Optional

import numpy as np

from legged_gym.deploy.dds_sim import SETTLED_S
from legged_gym.deploy.rehearsal import own_domain, rehearse

LATENCIES_MS = (0, 10, 15, 20, 25, 30)
COMMANDS = ((0.5, 0.0, 0.0), (1.0, 0.0, 0.0), (1.5, 0.0, 0.0), (0.0, 0.3, 0.0), (0.0, -0.3, 0.0),
            (0.0, 0.0, 1.0), (0.0, 0.0, -1.0))
SECONDS = 10.0  # [s] of policy per cell, simulated; SETTLED_S lies within
REQUIRED_MS = 20  # [ms] a real Go2's actuation latency lies below (docs/latency.md); above it, the margin
VX_TOLERANCE = 0.2  # [m/s] |settled vx - command| at the vx commands
AXES = ("vx", "vy", "yaw")
WORLD_NAMES = {"robot": "The stand-in, the Go2 as built (go2_dds_sim.py --world robot)",
               "unitree": "Unitree's simulator (unitree_mujoco_sim.py)"}
# the safety layer's reasons (safety.py), as the table names the check
CHECKS = (("stale lowstate", "stale"), ("mechanical range", "joint"), ("base tilted", "tilt"))


@dataclass
class Cell:
    world: str
    latency_ms: float
    command: tuple
    fell_at: Optional[float]  # [s] after the first lowcmd
    tripped_at: Optional[float]  # [s] when the safety layer latched damping mode
    trigger: Optional[str]  # its reason, as deploy_go2 printed it
    achieved: float  # the settled mean of the commanded component; NaN without a settled step

    @property
    def axis(self) -> int:
        return int(np.flatnonzero(self.command)[0])

    @property
    def error(self) -> float:
        return abs(self.achieved - self.command[self.axis])

    @property
    def walks(self) -> bool:
        return self.fell_at is None and self.tripped_at is None

    @property
    def check(self) -> Optional[str]:
        """The safety layer's check that tripped, in a word."""
        if self.trigger is None:
            return None
        return next((word for text, word in CHECKS if text in self.trigger), self.trigger)

    def text(self) -> str:
        """The table's cell: walks / falls S / trips S (check), then the settled tracking."""
        events = []
        if self.fell_at is not None:
            events.append((self.fell_at, f"falls {self.fell_at:.1f} s"))
        if self.tripped_at is not None:
            events.append((self.tripped_at, f"trips {self.tripped_at:.1f} s ({self.check})"))
        outcome = ", ".join(text for _, text in sorted(events)) or "walks"
        if math.isnan(self.achieved):
            return outcome
        return f"{outcome}: {self.achieved:.2f}, err {self.error:.2f}"

    def ready(self) -> bool:
        """What REQUIRED_MS asks of a cell: walks; at a vx command, within VX_TOLERANCE."""
        return self.walks and (self.axis != 0 or self.error <= VX_TOLERANCE)


def run_cell(export_dir: Path, world: str, latency_ms: float, command, seconds: float, domain: int,
             unitree_mujoco: Optional[Path] = None, profile: Optional[Path] = None) -> Cell:
    """One lockstep rehearsal on `domain`; `world` "unitree" needs `unitree_mujoco`; `profile`: that Go2's joints."""
    run = rehearse(export_dir, list(command), seconds, domain=domain, lockstep=True, latency_ms=latency_ms,
                   world="robot", unitree_mujoco=unitree_mujoco if world == "unitree" else None,
                   deploy_args=["--end_on_trip", "--log", os.devnull], profile=profile)
    tripped_at, trigger = run.tripped or (None, None)
    return Cell(world, latency_ms, tuple(command), run.fell_at, tripped_at, trigger,
                float(run.settled[int(np.flatnonzero(command)[0])]))


def matrix(export_dir: Path, worlds=("robot",), latencies=LATENCIES_MS, commands=COMMANDS, seconds=SECONDS,
           jobs: int = 2, unitree_mujoco: Optional[Path] = None, profile: Optional[Path] = None) -> list[Cell]:
    """Every cell of worlds x latencies x commands, `jobs` at a time, each job on its own DDS domain."""
    domains = queue.Queue()
    for j in range(jobs):  # 100 apart: clear of the next pids' own_domain, which other rehearsals take
        domains.put(1 + (own_domain() - 1 + 100 * j) % 200)

    def one(cell):
        domain = domains.get()
        try:
            return run_cell(export_dir, *cell, seconds, domain, unitree_mujoco, profile)
        finally:
            domains.put(domain)

    cells = [(w, lat, cmd) for w in worlds for lat in latencies for cmd in commands]
    with ThreadPoolExecutor(jobs) as pool:
        return list(pool.map(one, cells))


def command_label(command) -> str:
    axis = int(np.flatnonzero(command)[0])
    return f"{AXES[axis]} {command[axis]:+g}"


def table(cells: list[Cell]) -> str:
    """One markdown table per world: a row per latency, a column per command."""
    out = []
    for world in dict.fromkeys(c.world for c in cells):
        mine = [c for c in cells if c.world == world]
        commands = list(dict.fromkeys(c.command for c in mine))
        out += [f"{WORLD_NAMES[world]}; a cell: walks / falls at / trips at (check), then the settled mean of the "
                f"commanded component over {SETTLED_S[0]:g}-{SETTLED_S[1]:g} s and its error", "",
                "| latency ms | " + " | ".join(command_label(c) for c in commands) + " |",
                "|---" * (len(commands) + 1) + "|"]
        for latency in dict.fromkeys(c.latency_ms for c in mine):
            row = {c.command: c.text() for c in mine if c.latency_ms == latency}
            out.append(f"| {latency:g} | " + " | ".join(row.get(c, "") for c in commands) + " |")
        out.append("")
    return "\n".join(out)


def verdict(cells: list[Cell]) -> tuple[bool, list[Cell]]:
    """Ready, and the cells up to REQUIRED_MS that are not; False as well when no cell lies up to it."""
    required = [c for c in cells if c.latency_ms <= REQUIRED_MS]
    failing = [c for c in required if not c.ready()]
    return bool(required) and not failing, failing


def last_line(policy: str, cells: list[Cell]) -> str:
    """The machine-readable summary: "readiness: " and one JSON object."""
    ready, failing = verdict(cells)
    rows = [{**asdict(c), "walks": c.walks, "check": c.check, "error": c.error} for c in cells]
    for row in rows:
        row["achieved"] = None if math.isnan(row["achieved"]) else round(row["achieved"], 4)
        row["error"] = None if math.isnan(row["error"]) else round(row["error"], 4)
    summary = {"policy": policy, "ready": ready, "required_ms": REQUIRED_MS, "failing": len(failing), "cells": rows}
    return "readiness: " + json.dumps(summary, separators=(",", ":"))


def machine() -> str:
    """The CPU's model and core count, for the timing line."""
    try:
        model = next(ln.split(":", 1)[1].strip() for ln in Path("/proc/cpuinfo").read_text().splitlines()
                     if ln.startswith("model name"))
    except (OSError, StopIteration):
        model = platform.processor() or "unknown CPU"
    return f"{model}, {os.cpu_count()} cores"


class Stopwatch:
    """The wall clock and the CPU time of this process and its finished children since it was made."""

    def __init__(self):
        self.wall, self.cpu = time.monotonic(), self._cpu()

    @staticmethod
    def _cpu() -> float:
        own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
        return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime

    def line(self, cells: int) -> str:
        wall, cpu = time.monotonic() - self.wall, self._cpu() - self.cpu
        return (f"{cells} cells in {wall / 60:.1f} min of wall clock, {cpu / 60:.1f} min of CPU "
                f"({cpu / max(cells, 1):.0f} s a cell), on {machine()}")
