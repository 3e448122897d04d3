"""go2_position: the community-standard position-based Go2 (legged_gym / unitree_rl_gym's GO2RoughCfg).

The reference's numbers: PD with Kp 20, Kd 0.5, action scale 0.25, decimation 4
(50 Hz policy on 200 Hz physics), the standing default pose, legged_gym's
48-value observation and noise, and its rewards with the Go2 overrides. Where it
deviates, so that both policies are trained for the same world and measured by
the same protocol:
- terrain, friction and mass randomization and pushes are go2_sata's (at G = 1);
- command ranges are go2_sata's (vx -0.5..1.5, vy and yaw as SATA's), without a
  heading command;
- the critic is go2_sata's privileged one (clean observation, base height,
  friction, added mass) and the actor deploys with the same fitted velocity estimator;
- joint limits are the MJCF's (Unitree's), soft limits at 0.9 of them.
"""

from dataclasses import dataclass, field

from legged_gym import LEGGED_GYM_ROOT_DIR
from legged_gym.actuators import PDActuatorCfg
from legged_gym.robots import go2
from legged_gym.envs.base.legged_robot_config import (AssetCfg, DomainRandCfg, InitStateCfg, LeggedRobotCfg,
                                                      NoiseCfg, RewardsCfg)
from legged_gym.schedules import GrowthCfg


@dataclass
class PositionAssetCfg(AssetCfg):
    file: str = f"{LEGGED_GYM_ROOT_DIR}/resources/robots/go2/go2.xml"
    # the MJCF's own joint ranges (Unitree's URDF), not SATA's restricted ones [rad]
    front_thigh_range: tuple[float, float] = (-1.5708, 3.4907)
    rear_thigh_range: tuple[float, float] = (-0.5236, 4.5379)
    foot_bodies: tuple[str, ...] = go2.FEET
    penalize_contacts_on: tuple[str, ...] = ("thigh", "calf")  # body names containing these
    terminate_after_contacts_on: tuple[str, ...] = ("base",)


@dataclass
class PositionInitStateCfg(InitStateCfg):
    """Every episode starts standing in the default pose (hips +-0.1, thighs 0.8 front / 1.0 rear, calves -1.5)."""
    standing_fraction: float = 1.0
    stand_thigh: float = go2.STANDING["thigh"]  # front
    rear_stand_thigh: float = go2.REAR_STAND_THIGH
    stand_calf: float = go2.STANDING["calf"]


@dataclass
class PositionRewardScalesCfg:
    """legged_gym's reward weights with unitree_rl_gym's Go2 overrides; each x rewards.dt (the policy period)."""
    tracking_lin_vel: float = 1.0
    tracking_ang_vel: float = 0.5
    lin_vel_z: float = -2.0
    ang_vel_xy: float = -0.05
    torques: float = -2e-4
    dof_acc: float = -2.5e-7
    feet_air_time: float = 1.0
    collision: float = -1.0
    action_rate: float = -0.01
    dof_pos_limits: float = -10.0


@dataclass
class PositionRewardsCfg(RewardsCfg):
    scales: PositionRewardScalesCfg = field(default_factory=PositionRewardScalesCfg)
    dt: float = 0.02  # legged_gym scales by the policy period: 4 x 5 ms
    only_positive: bool = True
    tracking_sigma: float = 0.25  # exp(-error^2 / sigma)
    feet_air_time_target: float = 0.5  # [s]


@dataclass
class Go2PositionCfg(LeggedRobotCfg):
    asset: PositionAssetCfg = field(default_factory=PositionAssetCfg)
    init_state: PositionInitStateCfg = field(default_factory=PositionInitStateCfg)
    actuator: PDActuatorCfg = field(default_factory=PDActuatorCfg)
    # no growth: full capacity, and f_policy = 50 Hz makes every policy step 4 physics substeps
    growth: GrowthCfg = field(default_factory=lambda: GrowthCfg(fixed_G=1.0, f_start=50.0, f_end=50.0))
    domain_rand: DomainRandCfg = field(default_factory=lambda: DomainRandCfg(
        action_loss_prob=0.0, obs_loss_prob=0.0, init_fatigue=0.0))
    noise: NoiseCfg = field(default_factory=lambda: NoiseCfg(noise_level=1.0, gravity=0.05, fatigue=0.0))
    rewards: PositionRewardsCfg = field(default_factory=PositionRewardsCfg)
