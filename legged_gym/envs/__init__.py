"""Registered tasks."""

from legged_gym.envs.go2.go2_sata import Go2Sata
from legged_gym.envs.go2.go2_sata_config import Go2SataCfg
from legged_gym.utils.task_registry import task_registry

task_registry.register("go2_sata", Go2Sata, Go2SataCfg)
