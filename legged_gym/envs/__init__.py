"""Registered tasks: go2_sata and the paper's two ablations."""

from dataclasses import dataclass, field

from legged_gym.actuators import BiomechanicalActuatorCfg
from legged_gym.envs.base.legged_robot_ppo_config import LeggedRobotPPOCfg
from legged_gym.envs.go2.go2_sata import Go2Sata
from legged_gym.envs.go2.go2_sata_config import Go2SataCfg
from legged_gym.schedules import GrowthCfg
from legged_gym.utils.task_registry import task_registry


@dataclass
class Go2SataNoBiomechCfg(Go2SataCfg):
    """Ablation "w/o biomechanical model": no activation, Hill muscle or fatigue."""
    actuator: BiomechanicalActuatorCfg = field(
        default_factory=lambda: BiomechanicalActuatorCfg(activation=False, hill=False, fatigue=False))


@dataclass
class Go2SataNoGrowthCfg(Go2SataCfg):
    """Ablation "w/o growth": full capacity (G = 1) from the first step."""
    growth: GrowthCfg = field(default_factory=lambda: GrowthCfg(fixed_G=1.0))


task_registry.register("go2_sata", Go2Sata, Go2SataCfg, LeggedRobotPPOCfg)
task_registry.register("go2_sata_no_biomech", Go2Sata, Go2SataNoBiomechCfg, LeggedRobotPPOCfg)
task_registry.register("go2_sata_no_growth", Go2Sata, Go2SataNoGrowthCfg, LeggedRobotPPOCfg)
