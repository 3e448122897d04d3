from legged_gym.schedules.growth import Growth, GrowthCfg
from legged_gym.schedules.stages import (TurningStageCfg, final_stage, in_turning_stage, ramp_fraction,
                                         turning_reward_scales)

__all__ = ["Growth", "GrowthCfg", "TurningStageCfg", "final_stage", "in_turning_stage", "ramp_fraction",
           "turning_reward_scales"]
