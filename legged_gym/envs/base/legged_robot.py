"""Base task: a torque-driven legged robot in batched MuJoCo, rsl-rl's VecEnv contract.

`LeggedRobot` owns the step / reset / observation / reward plumbing. One policy
step: the growth schedule picks 1 or 2 physics substeps; on each, the
biomechanical actuator turns the held action into motor torques from the
current joint velocities, which reach the motors after each robot's actuation
latency (`latency.substeps`, drawn at its reset), and the batch steps. Then the state is read back
(NaN-safe), commands and pushes are updated, terminations and rewards computed,
finished environments reset, and observations built. Reward terms are the
subclass's `_reward_<name>` methods, weighted by `cfg.rewards.scales` x dt.
A robot task subclasses this and states its joints, observations and rewards.
"""

import dataclasses
from typing import Optional

import mujoco
import numpy as np
import torch
from tensordict import TensorDict

from legged_gym.actuators import make_actuator, ramped_upper
from legged_gym.deploy.profile import QUANTITIES, joint_values, load_profile
from legged_gym.envs.base.legged_robot_config import LeggedRobotCfg
from legged_gym.schedules import Growth, in_turning_stage, ramp_fraction, turning_reward_scales
from legged_gym.sim.batch_sim import BatchSim, build_spec, compile_spec, joint_ranges_of, motor_joints
from legged_gym.sim.terrain import Terrain
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.math import quat_rotate_inverse, yaw_of

# body-frame offsets of the terrain samples under the robot [m]
_FOOTPRINT = torch.stack(torch.meshgrid(torch.linspace(-0.3, 0.3, 5), torch.linspace(-0.15, 0.15, 3),
                                        indexing="ij"), -1).reshape(-1, 2)


def _lowest_point(model: mujoco.MjModel, data: mujoco.MjData, geom: int, corners: np.ndarray) -> float:
    """Lowest world z of a geom: exact for spheres and capsules, its bounding box otherwise."""
    xmat = data.geom_xmat[geom].reshape(3, 3)
    if model.geom_type[geom] in (mujoco.mjtGeom.mjGEOM_SPHERE, mujoco.mjtGeom.mjGEOM_CAPSULE):
        radius, half_length = model.geom_size[geom, :2]
        if model.geom_type[geom] == mujoco.mjtGeom.mjGEOM_SPHERE:
            half_length = 0.0
        return data.geom_xpos[geom, 2] - abs(xmat[2, 2]) * half_length - radius
    centre, half = model.geom_aabb[geom, :3], model.geom_aabb[geom, 3:]
    return (data.geom_xpos[geom] + (centre + corners * half) @ xmat.T)[:, 2].min()


class LeggedRobot:
    def __init__(self, cfg: LeggedRobotCfg, device: str = "cpu"):
        if cfg.env.num_envs <= 0:
            raise ConfigError(f"env.num_envs must be positive, got {cfg.env.num_envs}.")
        self.cfg = cfg
        self.device = torch.device(device)
        self.num_envs = cfg.env.num_envs
        self.rng = np.random.default_rng(cfg.env.seed)
        self.gen = torch.Generator().manual_seed(cfg.env.seed)
        self.terrain = Terrain(cfg.terrain, self.rng)
        spec = build_spec(cfg.asset.file, self.terrain, cfg.sim.dt, cfg.sim.solver_iterations, cfg.sim.ls_iterations)
        self.joint_names = motor_joints(spec)
        self.mechanical_limits = torch.tensor(list(joint_ranges_of(spec, self.joint_names).values()))
        trained = self._joint_ranges(self.joint_names)
        model = compile_spec(spec, {} if cfg.asset.mechanical_stops else trained)
        self.sim = BatchSim(model, self.num_envs, cfg.sim.threads, self.joint_names)
        self.num_actions = len(self.joint_names)
        self.growth = Growth(cfg.growth, cfg.sim.dt)
        self._randomize_dynamics()
        # the trained range: where the soft limits lie and beyond which an episode ends (the hard stops too,
        # unless asset.mechanical_stops)
        self.dof_limits = torch.tensor([trained[name] for name in self.joint_names])
        # each robot's (damping, friction loss, armature, motor strength) on all joints; with a profile, the
        # factors on the profile's per-joint values
        self.profile_joints = self._profile_joints()
        centre = self.sim.nominal_joint_dynamics() if self.profile_joints is None else np.ones(4)
        self.joint_dynamics = torch.from_numpy(np.tile(centre, (self.num_envs, 1))).float()
        self._init_buffers(model)
        self.latency_range = self._latency_range(cfg.latency.substeps)
        self.policy_step = 0  # policy steps since the run's first (the latency ramp and the turning stage)
        c = cfg.commands
        self.min_lin_vel_norm, self.pure_turn_share, self.max_turn_accel = (c.min_lin_vel_norm, c.pure_turn_share,
                                                                            c.max_turn_accel)
        self.actuator = make_actuator(cfg.actuator, self.num_envs, torch.from_numpy(self.sim.torque_bound).float(),
                                      cfg.sim.dt, self.default_dof_pos, self.latency_range[1], self._sent_frames())
        self.actuator.set_torque_limit(self.growth.tau_limit)
        self._prepare_reward_functions()
        self._check_schedules()
        self._enter_stages()
        self.reset_idx(torch.arange(self.num_envs))
        self._refresh_state()
        self.compute_observations()

    # ----- robot-specific hooks -------------------------------------------------------------
    def _sent_frames(self) -> int:
        """How many substeps of sent commands (`Actuator.sent`) the observation reads; none by default."""
        return 0

    def _joint_ranges(self, joint_names: list[str]) -> dict[str, tuple[float, float]]:
        """Hard joint limits the task imposes, by joint name."""
        raise NotImplementedError

    def _default_joint_pos(self, joint_names: list[str], standing: bool = False) -> torch.Tensor:
        """The lying reset pose (the observation's reference), or the standing one."""
        raise NotImplementedError

    def compute_observations(self) -> None:
        """Fill `self.obs_dict` (a TensorDict of observation groups)."""
        raise NotImplementedError

    # ----- set-up ---------------------------------------------------------------------------
    def _init_buffers(self, model: mujoco.MjModel) -> None:
        n, cfg = self.num_envs, self.cfg
        lo, hi = self.dof_limits.unbind(1)
        mid, half = (lo + hi) / 2, (hi - lo) / 2 * cfg.asset.soft_limit_fraction
        self.soft_dof_limits = torch.stack([mid - half, mid + half], 1)
        self.default_dof_pos = self._default_joint_pos(self.joint_names)
        self.spawn_height = max(cfg.init_state.base_height, self._lowest_height(model, self.default_dof_pos))
        self.stand_dof_pos = self._default_joint_pos(self.joint_names, standing=True)
        self.stand_height = self._lowest_height(model, self.stand_dof_pos)
        self.env_origins = torch.from_numpy(self.terrain.spawn_origins(n, self.rng)).float()
        self.actions = torch.zeros(n, self.num_actions)
        self.commands = torch.zeros(n, 3)
        self.fixed_commands = None
        self.episode_length_buf = torch.zeros(n, dtype=torch.long)
        self.reset_buf = torch.zeros(n, dtype=torch.bool)
        self.time_out_buf = torch.zeros(n, dtype=torch.bool)
        self.step_dt = cfg.sim.dt
        self._push_timer = 0.0
        self.diverged_count = 0
        self.diverged = torch.zeros(n, dtype=torch.bool)
        # physics substeps a joint has been beyond its limit + margin, and how many end the episode
        self.beyond_substeps = torch.zeros(n, dtype=torch.long)
        self.hold_substeps = round(cfg.asset.termination_hold_s / cfg.sim.dt)
        self.termination_flags = {}
        self.extras = {}
        self._refresh_state()
        self.last_dof_vel = torch.zeros_like(self.dof_vel)

    def _lowest_height(self, model: mujoco.MjModel, pose: torch.Tensor) -> float:
        """Lowest base height at which no collision geom is below the ground, over the reset-pose spread."""
        data = mujoco.MjData(model)
        collision = [g for g in range(model.ngeom) if model.geom(g).name.endswith("_collision")]
        corners = np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).reshape(3, -1).T
        lowest = 0.0
        for scale in self.cfg.init_state.joint_scale_range:
            data.qpos[:] = model.qpos0
            data.qpos[self.sim.qpos_adr] = pose.numpy() * scale
            data.qpos[2] = 0.0
            mujoco.mj_kinematics(model, data)
            for g in collision:
                lowest = min(lowest, _lowest_point(model, data, g, corners))
        return float(-lowest) + 0.005

    def _randomize_dynamics(self) -> None:
        dr, n, r = self.cfg.domain_rand, self.num_envs, self.rng
        self.added_mass = r.uniform(*dr.added_mass_range, n)
        offset = np.stack([r.uniform(*dr.com_offset_x, n), r.uniform(*dr.com_offset_y, n),
                           r.uniform(*dr.com_offset_z, n)], 1)
        links = [self.sim.model.body(self.sim.model.jnt_bodyid[self.sim.model.joint(j).id]).name
                 for j in self.joint_names]
        link_dm = r.uniform(*dr.link_mass_range, (n, len(links)))
        self.friction = r.uniform(*dr.friction_range, n)
        self.sim.randomize(self.cfg.asset.base_body, self.added_mass, offset, links, link_dm, self.friction)

    def _draw_joint_dynamics(self, env_ids: torch.Tensor) -> None:
        """New joints for robots `env_ids` (`domain_rand.joint_dynamics`): between the MJCF's and a draw over the
        ranges (the MJCF's itself for a `nominal_share` of them), by G times the share of the ranges' ramp done;
        with a profile, between its values and a draw of factors about them."""
        jd = self.cfg.domain_rand.joint_dynamics
        if not jd.randomize or len(env_ids) == 0:
            return
        if self.profile_joints is None:
            drawn = self._joint_draw(jd, len(env_ids))
            nominal = torch.from_numpy(self.sim.nominal_joint_dynamics()).float()
        else:  # factors on the profile's values
            drawn = 1 + (2 * torch.rand(len(env_ids), 4, generator=self.gen) - 1) * jd.profile_spread
            nominal = torch.ones(4)
        if not 0 <= jd.nominal_share <= 1:
            raise ConfigError(f"domain_rand.joint_dynamics.nominal_share is a share of the resets, 0 to 1; got "
                              f"{jd.nominal_share}.")
        if jd.nominal_share > 0:
            drawn[torch.rand(len(env_ids), generator=self.gen) < jd.nominal_share] = nominal
        opened = self.G * ramp_fraction(self.policy_step, jd.ramp_start_steps, jd.ramp_steps)
        self.joint_dynamics[env_ids] = nominal + (drawn - nominal) * opened
        values = self.joint_dynamics[env_ids]
        if self.profile_joints is not None:
            values = self.profile_joints[None] * values[:, None, :]
        self.sim.set_joint_dynamics(env_ids.numpy(), values.double().numpy())

    def _profile_joints(self) -> Optional[torch.Tensor]:
        """(njoints, 4) the fitted joints of `domain_rand.joint_dynamics.profile`, when one is given; without the
        draw, every robot's from now on."""
        jd = self.cfg.domain_rand.joint_dynamics
        if jd.profile is None:
            return None
        if not 0 <= jd.profile_spread < 1:
            raise ConfigError(f"domain_rand.joint_dynamics.profile_spread is a share of the profile's values, 0 to "
                              f"below 1; got {jd.profile_spread}.")
        profile = load_profile(jd.profile)
        per_joint = np.array([joint_values(profile, self.joint_names, q) for q in QUANTITIES]).T
        per_joint[:, 3] *= self.sim.nominal_joint_dynamics()[3]  # strength: a gain on the MJCF's gear
        if not jd.randomize:
            self.sim.set_joint_dynamics(np.arange(self.num_envs), np.repeat(per_joint[None], self.num_envs, axis=0))
        return torch.from_numpy(per_joint).float()

    def _joint_draw(self, jd, n: int) -> torch.Tensor:
        """n uniform draws of (damping, friction loss, armature, motor strength) over their ranges, the damping
        log-uniform with `log_damping`."""
        ranges = torch.tensor([jd.damping_range, jd.friction_range, jd.armature_range, jd.motor_strength_range])
        if (ranges[:, 0] > ranges[:, 1]).any() or (ranges[:3, 0] < 0).any():
            raise ConfigError(f"domain_rand.joint_dynamics ranges must be [low, high] with low <= high and "
                              f"damping, friction and armature >= 0; got {ranges.tolist()}.")
        if jd.log_damping:
            if ranges[0, 0] <= 0:
                raise ConfigError(f"domain_rand.joint_dynamics.log_damping draws the damping log-uniformly, so "
                                  f"its range must start above 0; got {ranges[0].tolist()}.")
            ranges[0] = ranges[0].log()
        drawn = ranges[:, 0] + torch.rand(n, 4, generator=self.gen) * (ranges[:, 1] - ranges[:, 0])
        if jd.log_damping:
            drawn[:, 0] = drawn[:, 0].exp()
        return drawn

    @staticmethod
    def _latency_range(substeps) -> tuple[int, int]:
        lo, hi = (int(d) for d in substeps)
        if not 0 <= lo <= hi:
            raise ConfigError(f"latency.substeps must be two whole numbers 0 <= lo <= hi, got {list(substeps)}.")
        return lo, hi

    def _prepare_reward_functions(self) -> None:
        scales = dataclasses.asdict(self.cfg.rewards.scales)
        self.reward_scales, self.reward_functions = {}, {}
        for name, weight in scales.items():
            if weight == 0:
                continue
            # the class's function, not the bound method: an env holding its own methods is a reference cycle, and
            # its worlds would outlive it until the next full garbage collection (robustness --all ran out of memory)
            fn = getattr(type(self), f"_reward_{name}", None)
            if fn is None:
                raise ConfigError(f"Reward '{name}' has a weight but {type(self).__name__} has no _reward_{name}.")
            self.reward_scales[name] = weight * self.cfg.rewards.dt
            self.reward_functions[name] = fn
        self.episode_sums = {name: torch.zeros(self.num_envs) for name in self.reward_scales}
        self.pure_turn_yaw_scale = self.cfg.rewards.pure_turn_tracking_yaw * self.cfg.rewards.dt

    # ----- state ----------------------------------------------------------------------------
    def _refresh_state(self) -> None:
        """Read the batch's state into torch tensors; non-finite values become 0 (those envs reset)."""
        qpos = torch.nan_to_num(torch.from_numpy(self.sim.qpos).float(), 0.0, 0.0, 0.0)
        qvel = torch.nan_to_num(torch.from_numpy(self.sim.qvel).float(), 0.0, 0.0, 0.0)
        self.base_pos = qpos[:, 0:3]
        self.base_quat = qpos[:, 3:7]
        self.dof_pos = qpos[:, 7:]
        self.dof_vel = qvel[:, 6:]
        self.base_lin_vel = quat_rotate_inverse(self.base_quat, qvel[:, 0:3])
        self.base_ang_vel = qvel[:, 3:6]  # free joints keep angular velocity in the body frame
        gravity = torch.tensor([[0.0, 0.0, -1.0]]).expand(self.num_envs, 3)
        self.projected_gravity = quat_rotate_inverse(self.base_quat, gravity)
        acc = torch.tensor(self.sim.sensordata[:, self.sim.acc_slice], dtype=torch.float32)
        self.imu_acc = torch.nan_to_num(acc, 0.0, 0.0, 0.0)
        self.base_height = self.base_pos[:, 2] - self._terrain_under(self.base_pos, self.base_quat).mean(1)

    def _terrain_under(self, pos: torch.Tensor, quat: torch.Tensor) -> torch.Tensor:
        """(n, 15) terrain heights on a grid under the body footprint, turned with the heading."""
        yaw = yaw_of(quat)[:, None]
        c, s = torch.cos(yaw), torch.sin(yaw)
        x = pos[:, :1] + c * _FOOTPRINT[:, 0] - s * _FOOTPRINT[:, 1]
        y = pos[:, 1:2] + s * _FOOTPRINT[:, 0] + c * _FOOTPRINT[:, 1]
        return self.terrain.height_at(x, y)

    @property
    def G(self) -> float:
        return self.growth.G

    @property
    def max_episode_length(self) -> int:
        return int(np.ceil(self.cfg.env.episode_length_s * self.growth.f_policy))

    @property
    def latency_upper(self) -> int:
        """The upper end of the latency range a reset draws from now (`latency.ramp_steps` raises it)."""
        lat = self.cfg.latency
        return ramped_upper(*self.latency_range, lat.ramp_steps, self.policy_step, lat.ramp_start_steps)

    def state_dict(self) -> dict:
        """Environment state a training checkpoint must restore: the growth step and the policy steps so far."""
        return {"growth": self.growth.state_dict(), "policy_step": self.policy_step}

    def load_state_dict(self, state: dict) -> None:
        self.growth.load_state_dict(state["growth"])
        # "latency_step": its name until the turning stage counted it too; a run from before either starts at 0
        self.policy_step = int(state.get("policy_step", state.get("latency_step", 0)))
        self._enter_stages()

    def _check_schedules(self) -> None:
        """Clear errors for the schedule settings a user can get wrong."""
        lat, turning, asset = self.cfg.latency, self.cfg.turning, self.cfg.asset
        joints = self.cfg.domain_rand.joint_dynamics
        steps = {"latency.ramp_steps": lat.ramp_steps, "latency.ramp_start_steps": lat.ramp_start_steps,
                 "turning.from_steps": turning.from_steps,
                 "asset.termination_from_steps": asset.termination_from_steps,
                 "asset.mechanical_stops_from_steps": asset.mechanical_stops_from_steps,
                 "domain_rand.joint_dynamics.ramp_steps": joints.ramp_steps,
                 "domain_rand.joint_dynamics.ramp_start_steps": joints.ramp_start_steps}
        negative = {name: n for name, n in steps.items() if n < 0}
        if negative:
            raise ConfigError(f"{', '.join(negative)} count policy steps (0: none), got "
                              f"{', '.join(str(n) for n in negative.values())}.")
        turn_accel = {"commands.max_turn_accel": self.cfg.commands.max_turn_accel,
                      "turning.max_turn_accel": turning.max_turn_accel}
        if min(turn_accel.values()) < 0:
            raise ConfigError(f"{' and '.join(turn_accel)} cap the centripetal acceleration a command asks for "
                              f"(0: no cap), so cannot be negative; got {list(turn_accel.values())}.")
        missing = [n for n in turning_reward_scales(turning) if n not in self.reward_functions]
        if turning.from_steps and missing:
            raise ConfigError(f"turning.from_steps sets reward weights, but this task has no {missing[0]} "
                              f"reward (rewards.scales.{missing[0]} = 0); give it one or set turning.from_steps=0.")

    def _enter_stages(self) -> None:
        """The stages the run has reached: the turning stage's tracking weights and command rules
        (`turning.from_steps`), the MJCF's joint stops in place of SATA's ranges
        (`asset.mechanical_stops_from_steps`)."""
        turning, asset = self.cfg.turning, self.cfg.asset
        if in_turning_stage(turning, self.policy_step):
            self.pure_turn_yaw_scale = turning.tracking_yaw * self.cfg.rewards.dt
            for name, weight in turning_reward_scales(turning).items():
                self.reward_scales[name] = weight * self.cfg.rewards.dt
            self.min_lin_vel_norm, self.pure_turn_share = turning.min_lin_vel_norm, turning.pure_turn_share
            self.max_turn_accel = turning.max_turn_accel
        if asset.mechanical_stops:
            mechanical = self.policy_step >= asset.mechanical_stops_from_steps
            self.sim.set_stops((self.mechanical_limits if mechanical else self.dof_limits).double().numpy())

    # ----- rsl-rl VecEnv ---------------------------------------------------------------------
    def get_observations(self) -> TensorDict:
        return self.obs_dict.to(self.device)

    def step(self, actions: torch.Tensor):
        clip = self.cfg.env.clip_actions
        self.actions = torch.nan_to_num(actions.detach().to("cpu", torch.float32)).clamp(-clip, clip)
        lost = torch.rand(self.num_envs, generator=self.gen) < self.cfg.domain_rand.action_loss_prob
        self.actuator.lose_actions(lost)
        self.actuator.set_torque_limit(self.growth.tau_limit)
        substeps = self.growth.substeps()
        self.policy_step += 1
        if self.policy_step in (self.cfg.turning.from_steps, self.cfg.asset.mechanical_stops_from_steps):
            self._enter_stages()
        diverged = np.zeros(self.num_envs, dtype=bool)
        for _ in range(substeps):
            q = torch.nan_to_num(torch.from_numpy(self.sim.qpos[:, 7:]).float(), 0.0, 0.0, 0.0)
            qdot = torch.nan_to_num(torch.from_numpy(self.sim.qvel[:, 6:]).float(), 0.0, 0.0, 0.0)
            self.sim.ctrl[:] = self.actuator.compute(self.actions, q, qdot).numpy()
            diverged |= self.sim.step()
        self.step_dt = substeps * self.cfg.sim.dt
        self._post_physics_step(diverged)
        dev = self.device
        return self.get_observations(), self.rew_buf.to(dev), self.reset_buf.to(dev), self.extras

    def _post_physics_step(self, diverged: np.ndarray) -> None:
        self.episode_length_buf += 1
        finite = np.isfinite(self.sim.qpos).all(1) & np.isfinite(self.sim.qvel).all(1)
        self.diverged = torch.from_numpy(diverged | ~finite)
        self._refresh_state()
        self._update_commands_and_pushes()
        self.check_termination()
        self.compute_reward()
        env_ids = self.reset_buf.nonzero().flatten()
        # rsl-rl ignores extras["log"] when "episode" is present: everything goes to "episode"
        self.extras = {"time_outs": self.time_out_buf.to(self.device), "episode": self._step_log()}
        self.reset_idx(env_ids)
        if len(env_ids):
            self._refresh_state()
        self.compute_observations()
        self.last_dof_vel = self.dof_vel.clone()

    def _step_log(self) -> dict:
        """Scalars logged every step: growth, divergences, and how many robots are up."""
        self.diverged_count += int(self.diverged.sum())
        return {"Growth/G": self.G, "Growth/torque_limit": self.growth.tau_limit,
                "Growth/policy_frequency": self.growth.f_policy, "Growth/step": float(self.growth.step_count),
                "Sim/diverged_total": float(self.diverged_count),
                "Metrics/base_height": self.base_height.mean().item(),
                "Metrics/standing_fraction": (self.base_height > 0.2).float().mean().item(),
                "Latency/max_substeps": float(self.latency_upper), **self._range_log(), **self._stage_log()}

    def _stage_log(self) -> dict:
        if not self.cfg.turning.from_steps:
            return {}
        return {"Stage/turning": float(in_turning_stage(self.cfg.turning, self.policy_step))}

    def _range_log(self) -> dict:
        """With mechanical stops: how far past the trained range the joints are, the robots' largest [rad]."""
        if not self.cfg.asset.mechanical_stops:
            return {}
        past = self._beyond(self.dof_limits).amax(1)
        return {"Metrics/past_trained_range_rad": past.mean().item(),
                "Metrics/past_trained_range_max_rad": past.max().item()}

    def _beyond(self, limits: torch.Tensor) -> torch.Tensor:
        """(n, joints) how far [rad] each joint is outside `limits` (joints, 2); 0 inside."""
        lo, hi = limits.unbind(1)
        return (lo - self.dof_pos).clamp(min=0) + (self.dof_pos - hi).clamp(min=0)

    def _update_commands_and_pushes(self) -> None:
        every = max(int(round(self.cfg.commands.resampling_time_s * self.growth.f_policy)), 1)
        due = (self.episode_length_buf % every == 0).nonzero().flatten()
        self._resample_commands(due)
        self._push_timer += self.step_dt
        if self.cfg.domain_rand.push_robots and self._push_timer >= self.cfg.domain_rand.push_interval_s:
            self._push_timer = 0.0
            self._push_robots()

    def _push_robots(self) -> None:
        """Kick every base: random planar linear and 3-D angular velocity, growing with G."""
        dr, n = self.cfg.domain_rand, self.num_envs
        lin, ang = dr.max_push_lin_vel * self.G, dr.max_push_ang_vel * self.G
        self.sim.qvel[:, 0:2] = self.rng.uniform(-lin, lin, (n, 2))
        self.sim.qvel[:, 3:6] = self.rng.uniform(-ang, ang, (n, 3))

    def command_ranges(self) -> tuple[tuple[float, float], ...]:
        """Command ranges at the current G: vx about its midpoint with half-width (max - min) G; vy, yaw x G."""
        c, G = self.cfg.commands, self.G
        mid, half = sum(c.lin_vel_x) / 2, (c.lin_vel_x[1] - c.lin_vel_x[0]) * G
        vx = (max(mid - half, c.lin_vel_x[0]), min(mid + half, c.lin_vel_x[1]))
        return vx, (c.lin_vel_y[0] * G, c.lin_vel_y[1] * G), (c.ang_vel_yaw[0] * G, c.ang_vel_yaw[1] * G)

    def set_fixed_commands(self, commands: torch.Tensor, observe: bool = True) -> None:
        """Hold every env at its own command (num_envs, 3) instead of sampling; for evaluation and play.
        `observe=False` leaves the current observation (and the estimator history) as it is: the policy
        then sees the command from its next step, as a robot would."""
        self.fixed_commands = commands.to(torch.float32).expand(self.num_envs, 3).clone()
        self.commands[:] = self.fixed_commands
        if observe:
            self.compute_observations()

    def _resample_commands(self, env_ids: torch.Tensor) -> None:
        if len(env_ids) == 0:
            return
        if self.fixed_commands is not None:
            self.commands[env_ids] = self.fixed_commands[env_ids]
            return
        ranges = torch.tensor(self.command_ranges(), dtype=torch.float32)
        u = torch.rand(len(env_ids), 3, generator=self.gen)
        commands = ranges[:, 0] + u * (ranges[:, 1] - ranges[:, 0])
        pure_turn = commands[:, :2].norm(dim=1) < self.min_lin_vel_norm
        if self.pure_turn_share:  # drawn only then, so that other tasks' random streams stay as they were
            pure_turn |= torch.rand(len(env_ids), generator=self.gen) < self.pure_turn_share
        commands[pure_turn, :2] = 0.0
        if self.max_turn_accel:
            yaw_max = ranges[2].abs().max().clamp(min=1e-6)
            speed = commands[:, :2].norm(dim=1).clamp(min=1e-6)
            commands[:, 2] *= (self.max_turn_accel / (speed * yaw_max)).clamp(max=1.0)
        self.commands[env_ids] = commands

    def check_termination(self) -> None:
        flipped = self.projected_gravity[:, 2] > 0
        outside = self._past_termination_margin()
        substeps = round(self.step_dt / self.cfg.sim.dt)
        self.beyond_substeps = torch.where(outside, self.beyond_substeps + substeps, 0)
        ends = self.policy_step >= self.cfg.asset.termination_from_steps
        beyond = outside & (self.beyond_substeps >= self.hold_substeps) & ends
        self.time_out_buf = self.episode_length_buf >= self.max_episode_length
        self.termination_flags = {"flipped": flipped, "joint_limit": beyond, "diverged": self.diverged,
                                  "time_out": self.time_out_buf}
        self.reset_buf = flipped | beyond | self.diverged | self.time_out_buf

    def _past_termination_margin(self) -> torch.Tensor:
        """Which robots have a joint past the trained range by more than the termination margin."""
        margin = self.cfg.asset.termination_margin
        if margin is None:
            return torch.zeros(self.num_envs, dtype=torch.bool)
        if self.cfg.asset.termination_margin_grows:
            margin /= max(self.G, 1e-3) ** 2
        return ((self.dof_pos < self.dof_limits[:, 0] - margin) | (self.dof_pos > self.dof_limits[:, 1] + margin)).any(1)

    def compute_reward(self) -> None:
        """The weighted terms of this step (kept in `reward_terms`, before any clipping) and their sum."""
        self.rew_buf = torch.zeros(self.num_envs)
        self.reward_terms = {}
        for name, fn in self.reward_functions.items():
            term = fn(self) * self._reward_scale(name)
            self.reward_terms[name] = term
            self.rew_buf += term
            self.episode_sums[name] += term
        if self.cfg.rewards.only_positive:
            self.rew_buf.clamp_(min=0.0)

    def _reward_scale(self, name: str):
        """A term's weight x dt; for tracking yaw, per robot where pure turns have their own weight
        (`rewards.pure_turn_tracking_yaw`, the turning stage's)."""
        scale = self.reward_scales[name]
        if name != "tracking_yaw" or not self.pure_turn_yaw_scale:
            return scale
        pure_turn = (self.commands[:, :2] == 0).all(1)
        return torch.where(pure_turn, self.pure_turn_yaw_scale, scale)

    # ----- resets -----------------------------------------------------------------------------
    def reset_idx(self, env_ids: torch.Tensor) -> None:
        """Reset environments `env_ids`: lying pose (or standing, for `standing_fraction` of them), fresh
        actuator state, commands; log their episodes."""
        if len(env_ids) == 0:
            return
        self._log_episodes(env_ids)
        ids = env_ids.numpy()
        n = len(ids)
        ip = self.cfg.init_state
        qpos = np.zeros((n, self.sim.model.nq))
        origins = self.env_origins[env_ids]
        quat = torch.tensor([[1.0, 0.0, 0.0, 0.0]]).expand(n, 4)
        ground = self._terrain_under(torch.cat([origins, torch.zeros(n, 1)], 1), quat).amax(1)
        standing = (torch.rand(n, generator=self.gen) < ip.standing_fraction).unsqueeze(1)
        qpos[:, 0:2] = origins.numpy()
        qpos[:, 2] = (ground + torch.where(standing[:, 0], self.stand_height, self.spawn_height)).numpy()
        qpos[:, 3] = 1.0
        scale = ip.joint_scale_range[0] + torch.rand(n, self.num_actions, generator=self.gen) * (
            ip.joint_scale_range[1] - ip.joint_scale_range[0])
        qpos[:, 7:] = (torch.where(standing, self.stand_dof_pos, self.default_dof_pos) * scale).numpy()
        self._draw_joint_dynamics(env_ids)
        self.sim.reset(ids, qpos, np.zeros((n, self.sim.model.nv)))
        zeta0 = torch.rand(n, self.num_actions, generator=self.gen) * self.cfg.domain_rand.init_fatigue * self.G
        self.actuator.reset(env_ids, zeta0)
        lo, hi = self.latency_range[0], self.latency_upper
        if self.actuator.delay.max_delay > 0:  # it holds values (in flight, or kept for the observation): clear them
            d = torch.randint(lo, hi + 1, (n,), generator=self.gen) if hi > 0 else torch.zeros(n, dtype=torch.long)
            self.actuator.delay.reset(env_ids, d)
        self._resample_commands(env_ids)
        self.actions[env_ids] = 0.0
        self.last_dof_vel[env_ids] = 0.0
        self.episode_length_buf[env_ids] = 0
        self.beyond_substeps[env_ids] = 0
        self._reset_observation_state(env_ids)

    def _reset_observation_state(self, env_ids: torch.Tensor) -> None:
        """Clear per-env observation memory (history, lost observations); subclasses extend."""

    def _log_episodes(self, env_ids: torch.Tensor) -> None:
        episode = self.extras.setdefault("episode", {})
        for name, sums in self.episode_sums.items():
            episode[f"rew_{name}"] = sums[env_ids].mean() / self.cfg.env.episode_length_s
            sums[env_ids] = 0.0
        for name, flags in self.termination_flags.items():
            episode[f"termination_{name}"] = flags[env_ids].float().mean()
