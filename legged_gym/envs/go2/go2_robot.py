"""What every Go2 task shares: joint ranges by name, the estimator's history, the privileged critic.

A Go2 task states its observation layout in `_init_buffers` (`obs_scale`,
`noise_scale`) and builds it in `compute_observations` with these helpers, so
that every Go2 policy deploys on the same sensors: an 11-frame history of
[q - q_default, qdot, acc, w, g] (noisy and scaled as the policy sees them)
feeds the velocity estimator, and the critic sees the clean observation plus
the base height above the terrain, the friction and the added base mass.
"""

import torch
from tensordict import TensorDict

from legged_gym.envs.base.legged_robot import LeggedRobot

ACC_SCALE = 0.1  # IMU specific force [m/s^2] to O(1) estimator inputs


class Go2Robot(LeggedRobot):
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

    def _reset_observation_state(self, env_ids):
        self.fresh[env_ids] = True

    def _observe(self, clean: torch.Tensor, q: slice, qdot: slice, w: slice, g: slice) -> None:
        """Noise, observation loss, history and critic for the scaled observation `clean`; the slices say
        where its joint positions, joint velocities, angular velocity and gravity lie."""
        clip = self.cfg.obs_scales.clip_observations
        noisy = clean
        if self.cfg.noise.add_noise:
            noisy = clean + (2 * torch.rand(clean.shape, generator=self.gen) - 1) * self.noise_scale
        # observation loss: the policy sees its previous observation again
        lost = (torch.rand(self.num_envs, generator=self.gen) < self.cfg.domain_rand.obs_loss_prob) & ~self.fresh
        self.policy_obs = torch.where(lost[:, None], self.policy_obs, noisy).clamp(-clip, clip)
        self._push_history(torch.cat([noisy[:, q], noisy[:, qdot], self.imu_acc * ACC_SCALE,
                                      noisy[:, w], noisy[:, g]], 1))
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
