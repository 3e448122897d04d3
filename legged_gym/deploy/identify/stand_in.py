"""The DDS stand-in (`dds_sim.DDSStandIn`) with its Go2 hung on a stand: the robot world (Unitree's joints) with
the base welded to the world at the hang height, its legs in the excitation's hold pose; everything else, the
messages, lockstep and the lowstate's IMU and feet, is the stand-in's own."""

import mujoco
import numpy as np

from legged_gym.deploy.dds_sim import DDSStandIn
from legged_gym.deploy.identify.model import HANG_HEIGHT
from legged_gym.deploy.sim2sim import as_built
from legged_gym.robots import go2


def hung_world(export_dir, spec: dict) -> mujoco.MjModel:
    """The Go2 as built, its base held at HANG_HEIGHT by a weld (its free joint stays: the IMU reads it)."""
    scene = mujoco.MjSpec.from_file(str(export_dir / spec["scene"]))
    as_built(scene, spec)
    scene.body("base").pos = [0.0, 0.0, HANG_HEIGHT]
    for key in list(scene.keys):
        scene.delete(key)
    scene.add_equality(type=mujoco.mjtEq.mjEQ_WELD, objtype=mujoco.mjtObj.mjOBJ_BODY, name1="base")
    return scene.compile()


class HungStandIn(DDSStandIn):
    def _place_robot(self, spec: dict, lying: bool, settle_s: float) -> None:
        del lying, settle_s  # a hung robot starts in the hold pose
        self.model = hung_world(self.export_dir, spec)
        self.data = mujoco.MjData(self.model)
        names = spec["joint_names"]
        qadr = [self.model.joint(n).qposadr[0] for n in names]
        self.data.qpos[qadr] = np.array(go2.pose(names, go2.STANDING))
        mujoco.mj_forward(self.model, self.data)

    def __init__(self, sdk, export_dir, **kwargs):
        self.export_dir = export_dir
        super().__init__(sdk, export_dir, [0.0, 0.0, 0.0], **kwargs)
