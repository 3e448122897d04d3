"""Unitree's own MuJoCo simulator and DDS bridge (unitreerobotics/unitree_mujoco), headless, as a stand-in for
the robot: the rehearsal against a world that is not ours.

The user's checkout gives the Go2 MJCF (`unitree_robots/go2/scene.xml`, Unitree's masses, joints, feet and
contacts) and the bridge (`simulate_python/unitree_sdk2py_bridge.py`: rt/lowstate from the MJCF's sensors, each
rt/lowcmd applied to the motors as it arrives). Nothing of it is copied here; this module only loads them and
steps the physics in real time at 5 ms, without Unitree's viewer, from the robot lying in the export's default
pose. Changes to the scene, both stated on the first line: the obstacle course in front of the robot is removed
(bars 1.2 m ahead), and the visual meshes are dropped when the checkout lacks them (a snapshot may; collisions
are primitives, so the physics is the same).
"""

import sys
import threading
import time
from pathlib import Path

import mujoco
import numpy as np

from legged_gym.deploy.dds_sim import is_damping
from legged_gym.deploy.export import start_qpos
from legged_gym.deploy.observation import body_frame, projected_gravity
from legged_gym.deploy.spec import load_spec
from legged_gym.metrics.falls import FallDetector
from legged_gym.metrics.summary import Summary
from legged_gym.utils.errors import ConfigError

SCENE = Path("unitree_robots") / "go2" / "scene.xml"
BRIDGE = Path("simulate_python") / "unitree_sdk2py_bridge.py"
DT = 0.005  # [s] unitree_mujoco's config.SIMULATE_DT


def unitree_scene(checkout: Path) -> tuple[mujoco.MjModel, list[str]]:
    """Unitree's Go2 scene, flat, and what was changed in it."""
    path = Path(checkout) / SCENE
    if not path.is_file() or not (Path(checkout) / BRIDGE).is_file():
        raise ConfigError(f"{checkout} is not a unitree_mujoco checkout (no {SCENE} or {BRIDGE}): "
                          "git clone https://github.com/unitreerobotics/unitree_mujoco and give its folder.")
    spec = mujoco.MjSpec.from_file(str(path))
    changes = []
    obstacles = [g for g in spec.worldbody.geoms if g.name != "floor"]
    for geom in obstacles:
        spec.delete(geom)
    changes.append(f"removed the {len(obstacles)} obstacles in front of the robot")
    missing = [m for m in spec.meshes if not (path.parent / spec.meshdir / m.file).is_file()]
    if missing:
        for geom in [g for g in spec.geoms if g.type == mujoco.mjtGeom.mjGEOM_MESH]:
            spec.delete(geom)
        for mesh in list(spec.meshes):
            spec.delete(mesh)
        changes.append(f"dropped the visual meshes ({len(missing)} mesh files missing)")
    spec.option.timestep = DT
    return spec.compile(), changes


def load_bridge(checkout: Path):
    """Unitree's UnitreeSdk2Bridge class from the checkout (its imports: unitree_sdk2py, pygame, its config)."""
    sys.path.insert(0, str(Path(checkout) / "simulate_python"))
    try:
        from unitree_sdk2py_bridge import UnitreeSdk2Bridge
    except ImportError as err:
        raise ConfigError(f"Unitree's bridge does not import ({err}): it needs unitree_sdk2py (README, Deploy on a "
                          "Go2) and pygame (pip install pygame).") from None
    return UnitreeSdk2Bridge


class UnitreeStandIn:
    """The scene and Unitree's bridge on `domain`, the robot lying in the export's default pose."""

    def __init__(self, sdk, checkout: Path, export_dir: Path, domain: int):
        spec = load_spec(export_dir)
        self.model, self.changes = unitree_scene(checkout)
        self.data = mujoco.MjData(self.model)
        names = spec["joint_names"]
        self.qadr = [self.model.joint(n).qposadr[0] for n in names]
        self.data.qpos[:] = start_qpos(self.model, names, np.asarray(spec["default_joint_pos"]))
        mujoco.mj_forward(self.model, self.data)
        sdk.channel.ChannelFactoryInitialize(domain, "lo")
        self.bridge = load_bridge(checkout)(self.model, self.data)
        self.torque_mode = False  # the newest lowcmd is in torque mode (not damping): what the summary records
        self._sub = sdk.channel.ChannelSubscriber("rt/lowcmd", sdk.LowCmd_)  # beside the bridge's own
        self._sub.Init(self._on_lowcmd, 10)
        self.stop = threading.Event()
        self.highest = float("nan")  # [m] the base's highest in torque mode

    def _on_lowcmd(self, msg) -> None:
        self.torque_mode = not is_damping(msg)

    def run(self, seconds: float, command) -> Summary:
        """Real-time physics for `seconds`; the summary of the robot while its lowcmd is in torque mode."""
        summary, falls, k, t0 = Summary(robots=1), FallDetector(1), 0, time.monotonic()
        self.highest = 0.0
        cmd = np.asarray(command, dtype=np.float64)[None]
        while not self.stop.is_set() and k * DT < seconds:
            mujoco.mj_step(self.model, self.data)
            k += 1
            d = self.data
            if self.torque_mode:
                v = body_frame(d.qpos[3:7], d.qvel[0:3])
                falls.update(np.array([d.qpos[2]]), np.array([projected_gravity(d.qpos[3:7])[2] > 0]), DT)
                summary.add(cmd, np.array([[v[0], v[1], d.qvel[5]]]), d.actuator_force[None].copy(),
                            np.zeros((1, 12)), [0.0])
                self.highest = max(self.highest, float(d.qpos[2]))
            time.sleep(max(0.0, t0 + k * DT - time.monotonic()))
        summary.falls, summary.seconds = falls.count, len(summary.cmd) * DT
        return summary
