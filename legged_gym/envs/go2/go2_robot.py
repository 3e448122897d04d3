"""What every Go2 task shares: joint ranges by name, the observation by layout, the estimator's history,
the privileged critic.

A Go2 task states its observation as `OBS_LAYOUT`, an order of named
quantities (`_observation_sources`); each name has one scale and one noise
(legged_gym's `obs_scales` and `noise`), and the export writes the same layout
to deploy.json. Every Go2 policy deploys on the same sensors: an 11-frame
history of [q - q_default, qdot, acc, w, g] (noisy and scaled as the policy
sees them) feeds the velocity estimator, and the critic sees the clean
observation plus the base height above the terrain, the friction and the
added base mass. `v` comes first in every layout: the estimator replaces it at
deployment.
"""

import torch
from tensordict import TensorDict

from legged_gym.envs.base.legged_robot import LeggedRobot

ACC_SCALE = 0.1  # IMU specific force [m/s^2] to O(1) estimator inputs


class Go2Robot(LeggedRobot):
    OBS_LAYOUT: tuple[str, ...] = ()  # the policy observation, in order; a task states it

    def _joint_ranges(self, joint_names):
        a = self.cfg.asset
        def limits(name):
            if "hip" in name:
                return a.hip_range
            if "thigh" in name:
                return a.front_thigh_range if name.startswith("F") else a.rear_thigh_range
            return a.calf_range
        return {name: limits(name) for name in joint_names}

    def _init_buffers(self, model):
        super()._init_buffers(model)
        self.privileged = (torch.from_numpy(self.friction).float()[:, None],
                           torch.from_numpy(self.added_mass).float()[:, None])
        frame = 2 * self.num_actions + 9
        self.history = torch.zeros(self.num_envs, self.cfg.estimator.history_length, frame)
        self.fresh = torch.ones(self.num_envs, dtype=torch.bool)
        scales, noise, sizes = self.observation_scales(), self._observation_noise(), self._observation_sizes()
        self.obs_slices, start = {}, 0
        for name in self.OBS_LAYOUT:
            self.obs_slices[name], start = slice(start, start + sizes[name]), start + sizes[name]
        self.obs_scale = torch.cat([torch.ones(sizes[n]) * torch.tensor(scales[n]) for n in self.OBS_LAYOUT])
        self.noise_scale = self.cfg.noise.noise_level * torch.cat(
            [torch.full((sizes[n],), noise.get(n, 0.0)) for n in self.OBS_LAYOUT]) * self.obs_scale
        self.num_obs = start
        self.policy_obs = torch.zeros(self.num_envs, self.num_obs)

    def _observation_sizes(self) -> dict[str, int]:
        j = self.num_actions
        return {"v": 3, "w": 3, "g": 3, "cmd": 3, "q - q_default": j, "qdot": j, "tau": j, "zeta": j,
                "last_action": j}

    def observation_scales(self) -> dict:
        """Scale of each observation quantity (legged_gym's obs_scales; cmd per component)."""
        s = self.cfg.obs_scales
        return {"v": s.lin_vel, "w": s.ang_vel, "g": 1.0, "cmd": list(s.commands), "q - q_default": s.dof_pos,
                "qdot": s.dof_vel, "tau": 1.0, "zeta": 1.0, "last_action": 1.0}

    def _observation_noise(self) -> dict[str, float]:
        """Uniform noise half-width of each quantity before scaling (x noise_level); absent: none."""
        nz = self.cfg.noise
        return {"v": nz.lin_vel, "w": nz.ang_vel, "g": nz.gravity, "q - q_default": nz.dof_pos, "qdot": nz.dof_vel,
                "zeta": nz.fatigue}

    def _observation_sources(self) -> dict[str, torch.Tensor]:
        """Every quantity a layout may name, unscaled: body-frame velocities, gravity, joints, actuator."""
        return {"v": self.base_lin_vel, "w": self.base_ang_vel, "g": self.projected_gravity, "cmd": self.commands,
                "q - q_default": self.dof_pos - self.default_dof_pos, "qdot": self.dof_vel,
                "tau": self.actuator.tau, "zeta": self.actuator.zeta, "last_action": self.actions}

    def _reset_observation_state(self, env_ids):
        self.fresh[env_ids] = True

    def compute_observations(self):
        """The layout's observation, scaled and noised, its loss, the estimator history and the critic."""
        sources = self._observation_sources()
        clean = torch.cat([sources[name] for name in self.OBS_LAYOUT], 1) * self.obs_scale
        clip = self.cfg.obs_scales.clip_observations
        noisy = clean
        if self.cfg.noise.add_noise:
            noisy = clean + (2 * torch.rand(clean.shape, generator=self.gen) - 1) * self.noise_scale
        # observation loss: the policy sees its previous observation again
        lost = (torch.rand(self.num_envs, generator=self.gen) < self.cfg.domain_rand.obs_loss_prob) & ~self.fresh
        self.policy_obs = torch.where(lost[:, None], self.policy_obs, noisy).clamp(-clip, clip)
        at = self.obs_slices
        self._push_history(torch.cat([noisy[:, at["q - q_default"]], noisy[:, at["qdot"]], self.imu_acc * ACC_SCALE,
                                      noisy[:, at["w"]], noisy[:, at["g"]]], 1))
        self.fresh[:] = False
        critic = torch.cat([clean.clamp(-clip, clip), self.base_height[:, None], *self.privileged], 1)
        self.obs_dict = TensorDict({
            "policy": self.policy_obs,
            "critic": critic,
            "estimator_history": self.history.flatten(1),
            "estimator_target": self.base_lin_vel.clone(),
        }, batch_size=[self.num_envs])

    def _push_history(self, frame):
        """Append a [q, qdot, acc, w, g] frame to the estimator history; fresh envs fill it with the frame."""
        self.history = torch.cat([self.history[:, 1:], frame[:, None]], 1)
        self.history[self.fresh] = frame[self.fresh, None]

    # ----- quantities several tasks' rewards share ---------------------------------------------
    def _soft_limit_violation(self):
        """Summed distance [rad] of the joints beyond their soft limits."""
        lo, hi = self.soft_dof_limits.unbind(1)
        return ((lo - self.dof_pos).clamp(min=0) + (self.dof_pos - hi).clamp(min=0)).sum(1)

    def _joint_acceleration_sq(self):
        """Summed squared joint accelerations [rad^2/s^4] over the last policy step."""
        return ((self.last_dof_vel - self.dof_vel) / self.step_dt).square().sum(1)
