"""Configuration of a torque-driven legged robot task, as typed dataclasses.

Defaults are the SATA paper's numbers (facts sheet sections 1-5) where the
paper gives them; a robot task subclasses `LeggedRobotCfg` and states only what
differs. Any field can be overridden from the command line (`--set
section.field=value`) and every run dumps the resolved tree to YAML.
"""

from dataclasses import dataclass, field
from typing import Optional

from legged_gym import LEGGED_GYM_ROOT_DIR
from legged_gym.actuators import BiomechanicalActuatorCfg, LatencyCfg
from legged_gym.robots import go2
from legged_gym.schedules import GrowthCfg, TurningStageCfg
from legged_gym.sim.terrain import TerrainCfg


@dataclass
class EnvCfg:
    num_envs: int = 4096
    episode_length_s: float = 10.0
    seed: int = 1
    clip_actions: float = 100.0


@dataclass
class SimCfg:
    dt: float = 0.005  # [s] physics step (200 Hz)
    threads: int = 0  # mujoco.batch threads; 0: all cores
    # the constraint solver's iterations and line-search iterations; None: the MJCF's (4 and 8, for speed).
    # More iterations approach the converged solution (the robustness suite's check)
    solver_iterations: Optional[int] = None
    ls_iterations: Optional[int] = None


@dataclass
class AssetCfg:
    file: str = f"{LEGGED_GYM_ROOT_DIR}/resources/robots/go2/go2.xml"
    base_body: str = "base"
    # SATA's restricted ranges, the hard limits of its torque model [rad]
    hip_range: tuple[float, float] = (-1.0472, 1.0472)
    front_thigh_range: tuple[float, float] = (0.0, 1.5)
    rear_thigh_range: tuple[float, float] = (0.0, 2.0)
    calf_range: tuple[float, float] = (-2.7227, -0.83776)
    # [rad] beyond a limit ends the episode... (None: no joint-limit termination, the trained range is the
    # soft-limit penalty's alone, as on a robot, whose stops are the mechanical ones)
    termination_margin: float | None = 0.05
    # ...once held there this long [s]. MuJoCo resolves a limit impact over a few substeps (a joint at
    # 25-30 rad/s overshoots its stop by up to 0.3 rad for up to 7 substeps, measured), where Isaac Gym's
    # limits barely yield; counting the overshoot ended 73-90% of episodes. 0: terminate at once.
    termination_hold_s: float = 0.05
    # True: the margin is termination_margin / G^2 (9 rad at G = 0.13, 0.6 rad at G = 0.5), the margin itself at
    # full capacity. With mechanical stops, the first policies' random torques swing joints through and past
    # the trained range: even 1.2 rad past it ended 98 % of episodes within 0.6 s (measured, 256 robots)
    termination_margin_grows: bool = False
    termination_from_steps: int = 0  # policy steps into the run before a joint held past the range ends episodes
    soft_limit_fraction: float = 0.9  # soft limits: this share of the range about its middle
    # False (the paper): the ranges above are the joints' hard stops. True: the joints stop where the MJCF's
    # do (the Go2's mechanical ranges) and the ranges above are the trained range, which only the soft-limit
    # penalty and the termination enforce, so that a joint past them is something the policy has met
    mechanical_stops: bool = False
    # policy steps into the run before the joints stop where the MJCF's do; until then SATA's ranges are the stops
    # as in the paper, and the robot learns to stand up with them (0: the MJCF's from the first step)
    mechanical_stops_from_steps: int = 0


@dataclass
class InitStateCfg:
    base_height: float = 0.10  # [m] above the terrain; raised to the lowest non-penetrating height
    hip: float = go2.LYING["hip"]  # [rad] left legs; right legs mirrored
    thigh: float = go2.LYING["thigh"]
    calf: float = go2.LYING["calf"]
    joint_scale_range: tuple[float, float] = (0.95, 1.05)  # reset joints = default x U(range)
    # share of resets standing instead of lying (paper: 0, every reset lying flat); an exploration aid
    # for small sample budgets: standing robots show the learner what walking pays
    standing_fraction: float = 0.0
    stand_thigh: float = go2.STANDING["thigh"]  # [rad] standing pose (hips as above)
    stand_calf: float = go2.STANDING["calf"]


@dataclass
class CommandsCfg:
    resampling_time_s: float = 5.0
    lin_vel_x: tuple[float, float] = (-0.5, 1.5)  # [m/s]
    lin_vel_y: tuple[float, float] = (-0.5, 0.5)  # [m/s]
    ang_vel_yaw: tuple[float, float] = (-1.5, 1.5)  # [rad/s]
    # linear commands with |(vx, vy)| below this become 0, so that exactly zero (turn in place, stand)
    # is trained; legged_gym uses 0.2, the paper's sampling has no such rule (0)
    min_lin_vel_norm: float = 0.0  # [m/s]
    pure_turn_share: float = 0.0  # the share of fresh commands whose linear part is zeroed besides (pure turns)
    # [m/s^2] the yaw-rate draw scaled into |yaw| <= this / |(vx, vy)|, so that no command asks for more
    # centripetal acceleration than this (0: none, the paper's)
    max_turn_accel: float = 0.0


@dataclass
class JointDynamicsCfg:
    """Each robot's joint model, drawn at its every reset, alike on its 12 joints: viscous damping, dry friction
    (MuJoCo's frictionloss), rotor armature, and the motors' strength (the torque a joint gets per commanded
    N m, as the actuator's gear). The ranges cover the Go2 models in use: this project's MJCF (damping 0.01,
    armature 0.01, no friction), Unitree's unitree_mujoco and MuJoCo Menagerie (damping 0.1, armature 0.01,
    frictionloss 0.2) and models with damping about 2 N m s/rad; strength is legged_gym's motor-strength
    spread. A robot's joint lies between the MJCF's and a draw over the ranges in proportion G, so the range
    grows with capacity as pushes do; at full capacity (evaluation) it is the draw."""
    randomize: bool = False  # False (the paper): every robot has the MJCF's joints
    # a robot profile (identify_go2.py's JSON): its fitted joints, per joint type, instead of the MJCF's. With
    # randomize false every robot has them; with randomize true they centre the draw: each robot's four
    # quantities are the profile's x U(1 - profile_spread, 1 + profile_spread), instead of the ranges below. Its
    # latency is a separate setting (evaluation/conditions.py)
    profile: Optional[str] = None
    profile_spread: float = 0.2
    damping_range: tuple[float, float] = (0.01, 2.5)  # [N m s/rad]
    # the damping log-uniform (each decade of the range as likely) instead of uniform: the models span two
    # decades (0.01 to about 2), and drawn uniformly four robots in five get over 0.5, where the hand-made
    # go2_sata_robot's walk at 1.5 m/s earns less than standing still (docs/training.md)
    log_damping: bool = False
    friction_range: tuple[float, float] = (0.0, 0.3)  # [N m]
    armature_range: tuple[float, float] = (0.005, 0.02)  # [kg m^2]
    motor_strength_range: tuple[float, float] = (0.9, 1.1)
    # the share of resets that keep the MJCF's joints (damping 0.01, no friction loss: the latency row and
    # `--nominal` judge them, and about one draw in 35 comes within 0.05 N m s/rad and 0.03 N m of them)
    nominal_share: float = 0.0
    # policy steps into the run before the ranges start to open from the MJCF's, and over which they open
    # (a draw's spread is G x the ramp's share); 0 and 0: open from the first step
    ramp_start_steps: int = 0
    ramp_steps: int = 0


@dataclass
class DomainRandCfg:
    added_mass_range: tuple[float, float] = (-1.0, 5.0)  # [kg] point mass on the base
    com_offset_x: tuple[float, float] = (-0.2, 0.2)  # [m] where that mass sits
    com_offset_y: tuple[float, float] = (-0.1, 0.1)
    com_offset_z: tuple[float, float] = (-0.1, 0.1)
    link_mass_range: tuple[float, float] = (-1 / 16, 5 / 16)  # [kg] on every leg link
    friction_range: tuple[float, float] = (0.5, 1.25)
    push_robots: bool = True
    push_interval_s: float = 4.0
    max_push_lin_vel: float = 1.5  # [m/s] x G
    max_push_ang_vel: float = 1.0  # [rad/s] x G
    init_fatigue: float = 0.2  # initial zeta ~ U(0, init_fatigue x G)
    action_loss_prob: float = 0.1  # the activation keeps its previous value
    obs_loss_prob: float = 0.1  # the observation keeps its previous value
    joint_dynamics: JointDynamicsCfg = field(default_factory=JointDynamicsCfg)


@dataclass
class ObsScalesCfg:
    lin_vel: float = 2.0
    ang_vel: float = 0.25
    dof_pos: float = 1.0
    dof_vel: float = 0.05
    commands: tuple[float, float, float] = (2.0, 2.0, 0.25)
    clip_observations: float = 100.0


@dataclass
class NoiseCfg:
    add_noise: bool = True
    noise_level: float = 1.5  # multiplies every scale below
    lin_vel: float = 0.1  # uniform half-widths, before the observation scale
    ang_vel: float = 0.2
    gravity: float = 0.2
    dof_pos: float = 0.01
    dof_vel: float = 1.5
    fatigue: float = 0.05


@dataclass
class RewardScalesCfg:
    """Weights of the `_reward_<name>` terms; each is multiplied by `rewards.dt`. 0 disables a term."""
    tracking_x: float = 10.0
    tracking_y: float = 5.0
    tracking_yaw: float = 5.0
    base_height: float = 5.0
    roll: float = -5.0
    vertical_vel: float = -5.0
    joint_limits: float = -5.0
    fatigue: float = -0.05
    joint_acc: float = -1e-6


@dataclass
class RewardsCfg:
    scales: RewardScalesCfg = field(default_factory=RewardScalesCfg)
    dt: float = 0.005  # [s] every weight is multiplied by this
    form: str = "paper"  # "paper" or "release": tracking-x and base-height posture forms
    base_height_target: float = 0.3  # [m] h_t
    tracking_sharpness: float = 4.0  # phi(x) = exp(-sharpness |x|)
    only_positive: bool = False  # clip the summed reward at 0 (legged_gym's only_positive_rewards)
    # the tracking-yaw weight of pure turns (commands with no linear part); 0: scales.tracking_yaw, as every
    # command (the paper)
    pure_turn_tracking_yaw: float = 0.0


@dataclass
class EstimatorObsCfg:
    history_length: int = 11  # frames of [q, qdot, acc, w, g]


@dataclass
class LeggedRobotCfg:
    env: EnvCfg = field(default_factory=EnvCfg)
    sim: SimCfg = field(default_factory=SimCfg)
    terrain: TerrainCfg = field(default_factory=TerrainCfg)
    asset: AssetCfg = field(default_factory=AssetCfg)
    init_state: InitStateCfg = field(default_factory=InitStateCfg)
    actuator: BiomechanicalActuatorCfg = field(default_factory=BiomechanicalActuatorCfg)
    latency: LatencyCfg = field(default_factory=LatencyCfg)
    growth: GrowthCfg = field(default_factory=GrowthCfg)
    turning: TurningStageCfg = field(default_factory=TurningStageCfg)
    commands: CommandsCfg = field(default_factory=CommandsCfg)
    domain_rand: DomainRandCfg = field(default_factory=DomainRandCfg)
    obs_scales: ObsScalesCfg = field(default_factory=ObsScalesCfg)
    noise: NoiseCfg = field(default_factory=NoiseCfg)
    rewards: RewardsCfg = field(default_factory=RewardsCfg)
    estimator: EstimatorObsCfg = field(default_factory=EstimatorObsCfg)
    name: Optional[str] = None  # the registered task name, filled in by the registry
