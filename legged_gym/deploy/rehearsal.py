"""The loopback rehearsal: go2_dds_sim.py and deploy_go2.py as two processes, the way a robot owner runs them."""

import re
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from legged_gym import LEGGED_GYM_ROOT_DIR

SCRIPTS = Path(LEGGED_GYM_ROOT_DIR) / "legged_gym" / "scripts"
SIM_LEAD_S = 1.5  # the stand-in starts first; Ctrl-C ends it once deploy_go2 has exited


@dataclass
class Rehearsal:
    sim_out: str
    deploy_out: str
    deploy_rc: int

    def figure(self, row: str) -> list[float]:
        """The numbers of one row of the stand-in's table ("achieved", "torque |tau|", ...)."""
        line = next(ln for ln in self.sim_out.splitlines() if ln.startswith(row))
        return [float(x) for x in re.findall(r"-?\d+\.\d+", line)]


def rehearse(export_dir: Path, command, seconds: float, fault=None, fault_at: float = 2.0, domain: int = 0,
             deploy_args=()) -> Rehearsal:
    cmd = ",".join(str(c) for c in command)
    sim_args = [sys.executable, str(SCRIPTS / "go2_dds_sim.py"), "--policy", str(export_dir), "--domain", str(domain),
                "--seconds", str(seconds + 120), "--command", cmd]
    if fault:
        sim_args += ["--fault", fault, "--fault_at", str(fault_at)]
    sim = subprocess.Popen(sim_args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        time.sleep(SIM_LEAD_S)
        deploy = subprocess.run([sys.executable, str(SCRIPTS / "deploy_go2.py"), "--policy", str(export_dir),
                                 "--net", "lo", "--domain", str(domain), "--seconds", str(seconds), "--command", cmd,
                                 *deploy_args], capture_output=True, text=True, timeout=seconds + 60)
        sim.send_signal(signal.SIGINT)
        sim_out, _ = sim.communicate(timeout=30)
    finally:
        sim.kill()
    return Rehearsal(sim_out, deploy.stdout + deploy.stderr, deploy.returncode)
