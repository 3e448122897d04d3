"""The conditions a policy is evaluated at, as config overrides: deployment, the nominal robot, a fixed latency,
one Go2 as a robot profile describes it; and the world a fine-tune for that Go2 trains in."""

from legged_gym.deploy.profile import latency_ms, load_profile
from legged_gym.envs.base.legged_robot_config import SimCfg
from legged_gym.utils.errors import ConfigError

# full capacity, nothing random but the robot itself, and the command applied at once (a latency
# is an explicit condition, `latency_overrides`, never a training ramp)
DEPLOYMENT = ["growth.fixed_G=1.0", "domain_rand.push_robots=false", "domain_rand.action_loss_prob=0",
              "domain_rand.obs_loss_prob=0", "noise.add_noise=false", "latency.substeps=[0,0]",
              "latency.ramp_steps=0", "latency.ramp_start_steps=0"]
# the robot of the export's scene.xml: Unitree's masses, friction 1, the MJCF's joints, no fatigue, the exact
# reset pose
NOMINAL = ["domain_rand.added_mass_range=[0,0]", "domain_rand.com_offset_x=[0,0]", "domain_rand.com_offset_y=[0,0]",
           "domain_rand.com_offset_z=[0,0]", "domain_rand.link_mass_range=[0,0]", "domain_rand.friction_range=[1,1]",
           "domain_rand.joint_dynamics.randomize=false", "domain_rand.init_fatigue=0",
           "init_state.joint_scale_range=[1,1]"]


def latency_substeps(ms: float, sim_dt: float = SimCfg.dt) -> int:
    """A latency in ms as whole physics substeps; ConfigError if it is not a multiple of the substep."""
    substeps = round(ms / (sim_dt * 1e3))
    if ms < 0 or abs(substeps * sim_dt * 1e3 - ms) > 1e-6:
        raise ConfigError(f"latency {ms:g} ms is not a whole number of {sim_dt * 1e3:g} ms physics substeps "
                          f"(0, {sim_dt * 1e3:g}, {2 * sim_dt * 1e3:g}, ...).")
    return substeps


def latency_overrides(ms: float) -> list[str]:
    """Every robot's torque (or PD target) reaches the motors `ms` after the state it was computed from."""
    d = latency_substeps(ms)
    return [f"latency.substeps=[{d},{d}]"]


def _profile_substeps(path) -> int:
    """Robot profile `path`'s latency to the nearest whole physics substep (the simulation's resolution)."""
    return round(latency_ms(load_profile(path)) / (SimCfg.dt * 1e3))


def profile_overrides(path) -> tuple[list[str], float]:
    """The Go2 of robot profile `path`: every robot with its fitted joints and its latency (to the nearest
    substep); also that latency in ms."""
    ms = _profile_substeps(path) * SimCfg.dt * 1e3
    return ["domain_rand.joint_dynamics.randomize=false", f"domain_rand.joint_dynamics.profile={path}",
            *latency_overrides(ms)], ms


def profile_training_overrides(path) -> list[str]:
    """A fine-tune for the Go2 of robot profile `path`: the joint draw centred on its values
    (`domain_rand.joint_dynamics.profile_spread` about them) and the latency range one substep either side of
    its latency."""
    substeps = _profile_substeps(path)
    return ["domain_rand.joint_dynamics.randomize=true", f"domain_rand.joint_dynamics.profile={path}",
            f"latency.substeps=[{max(substeps - 1, 0)},{substeps + 1}]"]
