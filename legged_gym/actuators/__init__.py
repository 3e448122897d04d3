from legged_gym.actuators.biomechanical import BiomechanicalActuator, BiomechanicalActuatorCfg

__all__ = ["BiomechanicalActuator", "BiomechanicalActuatorCfg"]
