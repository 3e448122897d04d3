"""Registered tasks: go2_sata, the paper's two ablations, go2_sata_turning (not the paper), go2_sata_fast
(the paper's method with its growth compressed 4x), go2_sata_fast_turning (both changes), go2_sata_robot
(that recipe for a real Go2: actuation latency, its Hill stage on the motors, the Go2's joint stops and randomized
joints), go2_sata_robot_sent (the
latency with the whole torque on the wire and the torques still in flight in its observation; not the paper) and
go2_position (the position-based baseline)."""

from dataclasses import dataclass, field

from legged_gym.actuators import BiomechanicalActuatorCfg, LatencyCfg
from legged_gym.envs.base.legged_robot_config import (AssetCfg, CommandsCfg, DomainRandCfg, JointDynamicsCfg,
                                                      RewardScalesCfg, RewardsCfg)
from legged_gym.envs.base.legged_robot_ppo_config import AlgorithmCfg, LeggedRobotPPOCfg, RunnerCfg
from legged_gym.envs.go2.go2_position import Go2Position
from legged_gym.envs.go2.go2_position_config import Go2PositionCfg
from legged_gym.envs.go2.go2_sata import Go2Sata, Go2SataSent
from legged_gym.envs.go2.go2_sata_config import Go2SataCfg
from legged_gym.schedules import GrowthCfg, TurningStageCfg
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


@dataclass
class Go2SataTurningCfg(Go2SataCfg):
    """Not the paper: tracking-yaw weight 25 (paper: 5) and pure turns in the command mix (linear
    commands under 0.25 m/s zeroed), so that the robot learns to turn in place. The paper's reward pays
    turning at 1 rad/s no more than standing still (docs/reproducing_sata.md)."""
    rewards: RewardsCfg = field(default_factory=lambda: RewardsCfg(scales=RewardScalesCfg(tracking_yaw=25.0)))
    commands: CommandsCfg = field(default_factory=lambda: CommandsCfg(min_lin_vel_norm=0.25))


def compressed_growth() -> GrowthCfg:
    """The paper's Gompertz growth 4x faster: k 1.2e-4, t0 6,000 substeps (paper: 3e-5, 24,000)."""
    return GrowthCfg(k=1.2e-4, t0=6000.0)


@dataclass
class Go2SataFastCfg(Go2SataCfg):
    """The paper's method with growth compressed 4x (k 1.2e-4, t0 6,000 substeps; paper: 3e-5, 24,000):
    with 4096 envs G reaches 0.5 near iteration 240 and 0.84 near 650. Everything else is the paper's."""
    growth: GrowthCfg = field(default_factory=compressed_growth)


@dataclass
class Go2SataFastTurningCfg(Go2SataTurningCfg):
    """go2_sata_turning's reward and commands with go2_sata_fast's growth: the one-hour recipe that also
    turns in place."""
    growth: GrowthCfg = field(default_factory=compressed_growth)


@dataclass
class Go2SataLatencyCfg(Go2SataFastTurningCfg):
    """go2_sata_fast_turning trained for a real Go2 with the whole torque on the wire: each episode's torques
    reach the motors 0 to 25 ms (0-5 substeps) after the state they were computed from. A policy trained with
    none falls at 15 ms (docs/evaluation.md); 25, not 20, so that 20 ms lies inside the trained range, not at its edge."""
    latency: LatencyCfg = field(default_factory=lambda: LatencyCfg(substeps=(0, 5)))


# go2_sata_robot's stages: go2_sata_fast's world until iteration 600 (24 policy steps each), then turning in
# place, the Go2's joint stops and the 0-25 ms latency ramped in to iteration 900, as the hand-made recipe had
# them; then the joint randomization ramped in to 1200, so that the gait meets its latency first
ROBOT_STAGE_STEPS = 600 * 24
ROBOT_RAMP_STEPS = 300 * 24
ROBOT_JOINTS_STEPS = ROBOT_STAGE_STEPS + ROBOT_RAMP_STEPS


@dataclass
class Go2SataRobotCfg(Go2SataLatencyCfg):
    """The policy for a real Go2, the whole recipe from random weights: go2_sata_fast's growth; the
    paper's reward and commands until iteration 600, then go2_sata_turning's (`turning`: linear commands under
    0.25 m/s pure turns, tracking-yaw weight 25 on every command, tracking x and y twice the paper's, and the
    yaw-rate draw of walking commands scaled under 1 m/s^2 / |v|, so that no command asks for a faster turn than
    the gait makes at its speed; from the first iteration they kept a from-scratch run lying down,
    `schedules/stages.py`); 0-25 ms of actuation
    latency, ramped in over iterations 600-900; the Hill stage on the motor drivers (`actuator.hill_on_motor`:
    the torque request and its damping gain are late, the damping meets the joint velocity of the moment,
    docs/deploy_json.md); from iteration 600 the Go2's
    mechanical joint stops, SATA's ranges kept as the trained range by the soft-limit penalty alone, at four times
    the paper's weight (no episode ends on a joint past them, as on the robot: with an end 0.15 rad past them
    half the episodes of a run with it ended there, and the run without it had the better rough ground
    and latency row, docs/training.md), and randomized joints (damping, log-uniform, friction
    loss, armature, motor strength), ramped in over iterations 900-1200, after the latency (ramped in with it,
    600-900, the run fell short at 20-25 ms; from the first iteration the robot side kept four runs lying down:
    SATA's stops are what the weak early robot stands up against); and ground
    friction from 0.4 (Unitree's simulator gives the Go2's feet 0.4; the paper's range starts at 0.5)."""
    rewards: RewardsCfg = field(default_factory=RewardsCfg)
    commands: CommandsCfg = field(default_factory=CommandsCfg)
    turning: TurningStageCfg = field(default_factory=lambda: TurningStageCfg(from_steps=ROBOT_STAGE_STEPS))
    actuator: BiomechanicalActuatorCfg = field(default_factory=lambda: BiomechanicalActuatorCfg(hill_on_motor=True))
    latency: LatencyCfg = field(default_factory=lambda: LatencyCfg(substeps=(0, 5), ramp_start_steps=ROBOT_STAGE_STEPS,
                                                                   ramp_steps=ROBOT_RAMP_STEPS))
    asset: AssetCfg = field(default_factory=lambda: AssetCfg(mechanical_stops=True, termination_margin=None,
                                                             mechanical_stops_from_steps=ROBOT_STAGE_STEPS))
    domain_rand: DomainRandCfg = field(default_factory=lambda: DomainRandCfg(
        friction_range=(0.4, 1.25), joint_dynamics=JointDynamicsCfg(
            randomize=True, log_damping=True, ramp_start_steps=ROBOT_JOINTS_STEPS, ramp_steps=ROBOT_RAMP_STEPS)))


# the hand-made recipe's std handling: the paper's entropy bonus while the robot learns to stand and walk, none in
# the last iterations (its std 4.65 -> 3.1 over 200 iterations at 0, rough ground back under its bar)
ROBOT_ENTROPY_OFF_STEPS = 1200 * 24


@dataclass
class Go2SataRobotPPOCfg(LeggedRobotPPOCfg):
    """The paper's PPO for 1,500 iterations, the entropy bonus off for the last 300. Faded with the capacity
    instead (x (1 - G)), two from-scratch runs never stood up (docs/training.md)."""
    runner: RunnerCfg = field(default_factory=lambda: RunnerCfg(max_iterations=1500))
    algorithm: AlgorithmCfg = field(
        default_factory=lambda: AlgorithmCfg(entropy_off_from_steps=ROBOT_ENTROPY_OFF_STEPS))


task_registry.register("go2_sata", Go2Sata, Go2SataCfg, LeggedRobotPPOCfg)
task_registry.register("go2_sata_no_biomech", Go2Sata, Go2SataNoBiomechCfg, LeggedRobotPPOCfg)
task_registry.register("go2_sata_no_growth", Go2Sata, Go2SataNoGrowthCfg, LeggedRobotPPOCfg)
task_registry.register("go2_sata_turning", Go2Sata, Go2SataTurningCfg, LeggedRobotPPOCfg)
task_registry.register("go2_sata_fast", Go2Sata, Go2SataFastCfg, LeggedRobotPPOCfg)
task_registry.register("go2_sata_fast_turning", Go2Sata, Go2SataFastTurningCfg, LeggedRobotPPOCfg)
task_registry.register("go2_sata_robot", Go2Sata, Go2SataRobotCfg, Go2SataRobotPPOCfg)
task_registry.register("go2_sata_robot_sent", Go2SataSent, Go2SataLatencyCfg, LeggedRobotPPOCfg)
task_registry.register("go2_position", Go2Position, Go2PositionCfg, LeggedRobotPPOCfg)
