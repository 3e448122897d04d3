from legged_gym.schedules.growth import Growth, GrowthCfg

__all__ = ["Growth", "GrowthCfg"]
