from legged_gym.actuators.base import Actuator
from legged_gym.actuators.biomechanical import BiomechanicalActuator, BiomechanicalActuatorCfg
from legged_gym.actuators.delay import Delay, LatencyCfg, ramped_upper
from legged_gym.actuators.pd import PDActuator, PDActuatorCfg
from legged_gym.utils.errors import ConfigError

__all__ = ["Actuator", "BiomechanicalActuator", "BiomechanicalActuatorCfg", "Delay", "LatencyCfg", "PDActuator",
           "PDActuatorCfg", "make_actuator", "ramped_upper"]

ACTUATORS = {cls.__name__: cls for cls in (BiomechanicalActuator, PDActuator)}


def make_actuator(cfg, num_envs: int, torque_bound, dt: float, default_dof_pos, max_delay: int = 0,
                  keep_sent: int = 0) -> Actuator:
    """The actuator class a task's config names (`actuator.class_name`): torque requests (SATA) or joint-position
    targets (PD); `max_delay`: the most substeps of actuation latency it must hold in flight; `keep_sent`: how
    many substeps of sent commands the observation reads (`Actuator.sent`)."""
    if cfg.class_name not in ACTUATORS:
        raise ConfigError(f"actuator.class_name '{cfg.class_name}' is not one of {', '.join(ACTUATORS)}.")
    return ACTUATORS[cfg.class_name](cfg, num_envs, torque_bound, dt, default_dof_pos, max_delay, keep_sent)
