from legged_gym.actuators.biomechanical import BiomechanicalActuator, BiomechanicalActuatorCfg
from legged_gym.actuators.pd import PDActuator, PDActuatorCfg

__all__ = ["BiomechanicalActuator", "BiomechanicalActuatorCfg", "PDActuator", "PDActuatorCfg", "make_actuator"]


def make_actuator(cfg, num_envs: int, torque_bound, dt: float, default_dof_pos):
    """The actuator a task's config names by its type: torque requests (SATA) or joint-position targets (PD)."""
    if isinstance(cfg, PDActuatorCfg):
        return PDActuator(cfg, num_envs, torque_bound, dt, default_dof_pos)
    return BiomechanicalActuator(cfg, num_envs, torque_bound, dt)
