from legged_gym.actuators.delay import Delay, LatencyCfg
from legged_gym.actuators.biomechanical import BiomechanicalActuator, BiomechanicalActuatorCfg
from legged_gym.actuators.pd import PDActuator, PDActuatorCfg

__all__ = ["BiomechanicalActuator", "BiomechanicalActuatorCfg", "Delay", "LatencyCfg", "PDActuator", "PDActuatorCfg",
           "make_actuator"]


def make_actuator(cfg, num_envs: int, torque_bound, dt: float, default_dof_pos, max_delay: int = 0):
    """The actuator a task's config names by its type: torque requests (SATA) or joint-position targets (PD);
    `max_delay`: the most substeps of actuation latency it must hold in flight."""
    if isinstance(cfg, PDActuatorCfg):
        return PDActuator(cfg, num_envs, torque_bound, dt, default_dof_pos, max_delay)
    return BiomechanicalActuator(cfg, num_envs, torque_bound, dt, max_delay)
