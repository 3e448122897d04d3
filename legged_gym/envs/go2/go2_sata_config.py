"""go2_sata: the Unitree Go2 with SATA's biomechanical torque model and growth.

The base config's defaults already are the paper's numbers; this task states
the Go2 asset. The ablations of the paper are registered beside it.
"""

from dataclasses import dataclass, field

from legged_gym import LEGGED_GYM_ROOT_DIR
from legged_gym.envs.base.legged_robot_config import AssetCfg, LeggedRobotCfg


@dataclass
class Go2SataCfg(LeggedRobotCfg):
    asset: AssetCfg = field(default_factory=lambda: AssetCfg(
        file=f"{LEGGED_GYM_ROOT_DIR}/resources/robots/go2/go2.xml"))
