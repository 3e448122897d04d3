"""The loopback rehearsal: go2_dds_sim.py and deploy_go2.py as two processes, the way a robot owner runs them.

In real time (the default, `rehearse_go2.py`'s table) or in lockstep (`lockstep`, the tests and the readiness
matrix): both processes with --lockstep, the physics stepped once per lowcmd; `latency_ms`, the stand-in applies
each lowcmd that many milliseconds (lockstep: physics steps) late. A loaded CPU cannot keep deploy_go2's 200 Hz, and its
late ticks are latency that trips the policy; lockstep checks the same DDS messages, CRC, motor order, safety
layer and controller deterministically, and should equal deploy_mujoco's lockstep rollout but for float32.
"""

import os
import re
import signal
import subprocess
import sys
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np

from legged_gym import LEGGED_GYM_ROOT_DIR
from legged_gym.deploy.run_log import read_run_log
from legged_gym.deploy.sim2sim import rollout
from legged_gym.deploy.spec import load_spec

SCRIPTS = Path(LEGGED_GYM_ROOT_DIR) / "legged_gym" / "scripts"
STAND_IN_START_S = 60.0  # [s] for go2_dds_sim.py's imports and channels on a busy core


def own_core(process: str):
    """A `preexec_fn` that pins the stand-in ("sim") and the controller ("deploy") to different cores, as a
    robot's motor boards and its computer are: sharing 2 cores, they preempted each other (16-46 of 1,400
    ticks over 1.5x the period, and go2_sata fell or tripped the safety layer in 3 of 4 rehearsals at 1 m/s,
    where one more 5 ms substep of latency makes it fall); pinned, 0-4 late ticks and 4 of 4 walked.
    None (no pinning) on a single core or off Linux."""
    cores = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []
    if len(cores) < 2:
        return None
    core = cores[-1] if process == "sim" else cores[0]
    return lambda: os.sched_setaffinity(0, {core})


def start_stand_in(args: list[str], script: str = "go2_dds_sim", pin: bool = True) -> tuple[subprocess.Popen, str]:
    """The stand-in `script` (go2_dds_sim, or unitree_mujoco_sim) with `args` on its own core (`pin`), once its
    channels are open (its line "<script>: ..."), and what it has said so far. A fixed head start was not enough on a
    busy machine: deploy_go2 gave up waiting for lowstate before the stand-in had imported."""
    sim = subprocess.Popen([sys.executable, str(SCRIPTS / f"{script}.py"), *args], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, preexec_fn=own_core("sim") if pin else None)
    marker = "unitree_mujoco:" if script == "unitree_mujoco_sim" else f"{script}:"
    watchdog = threading.Timer(STAND_IN_START_S, sim.kill)
    watchdog.start()
    said = ""
    try:
        while not said.splitlines()[-1:] or not said.splitlines()[-1].startswith(marker):
            line = sim.stdout.readline()
            if not line:  # the stand-in exited, or the watchdog ended it
                raise RuntimeError(f"{script}.py did not start within {STAND_IN_START_S:.0f} s:\n{said}")
            said += line
    finally:
        watchdog.cancel()
    return sim, said


@dataclass
class Rehearsal:
    sim_out: str
    deploy_out: str
    deploy_rc: int

    def figure(self, row: str) -> list[float]:
        """The numbers of one row of the stand-in's table ("achieved", "torque |tau|", ...)."""
        line = next(ln for ln in self.sim_out.splitlines() if ln.startswith(row))
        return [float(x) for x in re.findall(r"-?\d+\.\d+", line)]

    @property
    def height(self) -> float:
        """[m] the base's at the end of torque mode."""
        return float(re.search(r"base height at the end of torque mode: ([\d.na]+) m", self.sim_out).group(1))

    @property
    def log_path(self) -> Path:
        return Path(re.search(r"run log: (.+) \(\d+ ticks\)", self.deploy_out).group(1))

    @property
    def falls(self) -> int:
        return int(re.search(r"falls: (\d+) of", self.sim_out).group(1))

    @property
    def fell_at(self) -> Optional[float]:
        """[s] after the first lowcmd, when the robot first fell in torque mode; None: it did not."""
        found = re.search(r"first fall: at ([\d.]+) s", self.sim_out)
        return float(found.group(1)) if found else None

    @property
    def tripped(self) -> Optional[tuple[float, str]]:
        """When deploy_go2's safety layer latched damping mode and why; None: no trigger."""
        found = re.search(r"safety: damping mode at ([\d.]+) s: (.+)", self.deploy_out)
        return (float(found.group(1)), found.group(2)) if found else None

    @property
    def settled(self) -> np.ndarray:
        """[m/s, m/s, rad/s] the mean body velocity over dds_sim.SETTLED_S (up to a fall); NaN without one."""
        found = re.search(r"settled velocity, .+: vx (\S+) vy (\S+) yaw (\S+)", self.sim_out)
        return np.array([float(x) for x in found.groups()])

    def past_trained_range(self, export_dir: Path) -> tuple[float, str]:
        """[rad] the farthest a joint went past the range its policy was trained to keep (deploy.json's
        `joint_limits`) while the policy ran, stand-up included, and which joint; from deploy_go2's run log."""
        spec, log = load_spec(export_dir), read_run_log(self.log_path)
        ran = np.array([tick["mode"] == "policy" for tick in log.ticks])
        q, limits = log.series("q")[ran], np.asarray(spec["joint_limits"])
        past = np.maximum(limits[:, 0] - q, q - limits[:, 1]).clip(min=0.0).max(0, initial=0.0)
        return float(past.max()), spec["joint_names"][int(past.argmax())]


def own_domain() -> int:
    """A DDS domain of this process's own (1-200, by its pid): two rehearsals on one domain hear each other (one's
    stand-in steps on the other's lowcmd, and its deploy_go2 reads both stand-ins), as when two test runs share
    a machine."""
    return 1 + os.getpid() % 200


def rehearse(export_dir: Path, command, seconds: float, fault=None, fault_at: float = 2.0, domain=None,
             deploy_args=(), lockstep: bool = False, world: str = "robot", remote: str = "",
             unitree_mujoco: Optional[Path] = None, latency_ms: float = 0.0,
             profile: Optional[Path] = None) -> Rehearsal:
    """`command` None: deploy_go2 steered by the stand-in's scripted `remote` (remote.py's format); otherwise a
    scripted run at `command`. `world`: the stand-in's (sim2sim.WORLDS). `unitree_mujoco`: a checkout of Unitree's
    simulator, the stand-in instead of go2_dds_sim (no remote, fault or world). `domain`: by default this process's
    own (`own_domain`). The processes are pinned to cores in real time only: lockstep's figures do not depend on
    it, and concurrent lockstep rehearsals share the cores better unpinned. `profile`: a robot profile's Go2 in
    either stand-in (its joints; the latency stays `latency_ms`)."""
    domain = own_domain() if domain is None else domain
    cmd = ",".join(str(c) for c in (command if command is not None else [0.0, 0.0, 0.0]))
    pacing = ["--lockstep"] if lockstep else []
    sim_args = ["--policy", str(export_dir), "--domain", str(domain), "--seconds", str(seconds + 120), "--command", cmd,
                "--latency_ms", str(latency_ms), *pacing, *(["--profile", str(profile)] if profile else [])]
    if unitree_mujoco is not None:
        sim, first = start_stand_in([*sim_args, "--unitree_mujoco", str(unitree_mujoco)], "unitree_mujoco_sim",
                                    pin=not lockstep)
    else:
        sim_args += ["--world", world, "--remote", remote]
        if fault:
            sim_args += ["--fault", fault, "--fault_at", str(fault_at)]
        sim, first = start_stand_in(sim_args, pin=not lockstep)
    steer = ["--command", cmd] if command is not None else []
    try:
        deploy = subprocess.run([sys.executable, str(SCRIPTS / "deploy_go2.py"), "--policy", str(export_dir),
                                 "--net", "lo", "--domain", str(domain), "--seconds", str(seconds), *steer,
                                 *pacing, *deploy_args], capture_output=True, text=True, timeout=seconds + 60,
                                preexec_fn=None if lockstep else own_core("deploy"))
        sim.send_signal(signal.SIGINT)  # Ctrl-C ends the stand-in once deploy_go2 has exited
        sim_out = first + sim.communicate(timeout=30)[0]
    finally:
        sim.kill()
    return Rehearsal(sim_out, deploy.stdout + deploy.stderr, deploy.returncode)


TRACKING_COMMANDS = ([0.5, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0])


def tracking_rows(export_dir: Path, seconds: float, commands=TRACKING_COMMANDS, lockstep: bool = False,
                  world: str = "robot") -> list[str]:
    """One markdown row per command: the rehearsal (real time, or `lockstep`) in the stand-in's `world`, and
    deploy_mujoco in lockstep and with one substep of latency in the same world; the tracked component (vx, or yaw
    for a turn) and mean |tau|; how far a joint went past its trained range (the safety layer warns past
    its margin)."""
    rows = []
    for command in commands:
        axis = 2 if command[2] else 0
        run = rehearse(export_dir, command, seconds, lockstep=lockstep, world=world)
        trip = next((ln.split(": ", 1)[1] for ln in run.deploy_out.splitlines() if ln.startswith("safety:")), "?")
        cells = [f"{run.figure('achieved')[axis]:.3f}", f"{run.figure('torque |tau|')[0]:.2f}"]
        for latency in (0, 1):
            f = rollout(export_dir, command, seconds, latency_substeps=latency, world=world).figures()
            cells += [f"{f['vel'][axis]:.3f}", f"{f['tau_mean']:.2f}"]
        past, joint = run.past_trained_range(export_dir)
        rows.append(f"| {Path(export_dir).name} | {command} | " + " | ".join(cells)
                    + f" | {past:.2f} ({joint}) | {run.falls} | {trip} |")
    return rows


TABLE_HEADER = ("| policy | command vx,vy,yaw | rehearsal: achieved | rehearsal: mean \\|tau\\| N m | lockstep: achieved | "
                "lockstep: \\|tau\\| | latency 1: achieved | latency 1: \\|tau\\| | past trained range rad | falls | "
                "safety |\n|---|---|---|---|---|---|---|---|---|---|---|")
