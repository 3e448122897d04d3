"""What every Go2 task shares: joint ranges by name, the observation by layout, the estimator's history,
the privileged critic.

A Go2 task states its observation as `OBS_LAYOUT`, an order of names from the
observation table (`observations.py`: each term's source, scale and noise, as
legged_gym's `obs_scales` and `noise`); the export writes the same terms to
deploy.json. Every Go2 policy deploys on the same sensors: an 11-frame history
of `HISTORY_FRAME` ([q - q_default, qdot, acc, w, g], noisy and scaled as the
policy sees them) feeds the velocity estimator, and the critic sees the clean
observation plus the base height above the terrain, the friction and the
added base mass (and, where they are randomized, each robot's joints). `v`
comes first in every layout: the estimator replaces it at deployment. `mirror`
gives every observation group and the action as the robot mirrored left to
right would see them (the symmetry extension's input, `learning/symmetry.py`).
"""

import torch
from tensordict import TensorDict

from legged_gym.envs.base.legged_robot import LeggedRobot
from legged_gym.envs.go2.observations import HISTORY_FRAME, SENT_SOURCE, TERMS, mirror_map
from legged_gym.robots import go2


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
        jd = self.cfg.domain_rand.joint_dynamics
        ranges = torch.tensor([jd.damping_range, jd.friction_range, jd.armature_range, jd.motor_strength_range])
        if jd.profile is not None:  # the draw's factors on a profile's values
            ranges = torch.tensor([[1 - jd.profile_spread, 1 + jd.profile_spread]] * 4)
        self.joint_dynamics_ranges = ranges if jd.randomize else None
        self.history = torch.zeros(self.num_envs, self.cfg.estimator.history_length,
                                   sum(self.observation_size(n) for n in HISTORY_FRAME))
        self.fresh = torch.ones(self.num_envs, dtype=torch.bool)
        sizes = {t: self.observation_size(t) for t in self.OBS_LAYOUT}
        self.obs_slices, start = {}, 0
        for t in self.OBS_LAYOUT:
            self.obs_slices[t], start = slice(start, start + sizes[t]), start + sizes[t]
        self.obs_scale = torch.cat([torch.ones(sizes[t]) * torch.tensor(self.observation_scale(t))
                                    for t in self.OBS_LAYOUT])
        half = [TERMS[t].noise(self.cfg.noise) if TERMS[t].noise else 0.0 for t in self.OBS_LAYOUT]
        self.noise_scale = self.cfg.noise.noise_level * torch.cat(
            [torch.full((sizes[t],), h) for t, h in zip(self.OBS_LAYOUT, half)]) * self.obs_scale
        self.num_obs = start
        self.policy_obs = torch.zeros(self.num_envs, self.num_obs)
        self.mirror_maps = self._mirror_maps()

    def _mirror_maps(self) -> dict:
        """(index, sign) of each observation group's mirror and the action's; what only the critic sees (base
        height, friction, mass, joints alike on all 12) reads the same mirrored."""
        def as_tensors(index, sign):
            return torch.tensor(index), torch.tensor(sign)
        layout = mirror_map(self.OBS_LAYOUT, self.joint_names)
        extra = 1 + sum(p.shape[1] for p in self._privileged())
        frame_index, frame_sign = mirror_map(HISTORY_FRAME, self.joint_names)
        frames = self.cfg.estimator.history_length
        return {
            "policy": as_tensors(*layout),
            "critic": as_tensors(layout[0] + list(range(self.num_obs, self.num_obs + extra)),
                                 layout[1] + [1.0] * extra),
            "estimator_history": as_tensors([f * len(frame_index) + i for f in range(frames) for i in frame_index],
                                            frame_sign * frames),
            "estimator_target": as_tensors(*mirror_map(("v",), self.joint_names)),
            "actions": as_tensors(*go2.mirror_joints(self.joint_names)),
        }

    def mirror(self, group: str, x: torch.Tensor) -> torch.Tensor:
        """`x` (..., size) of observation group `group` (or "actions") as the mirrored robot has it."""
        index, sign = self.mirror_maps[group]
        return x[..., index.to(x.device)] * sign.to(x.device, x.dtype)

    def observation_size(self, name: str) -> int:
        return (self.num_actions if TERMS[name].per_joint else 3) * TERMS[name].frames

    def _sent_frames(self) -> int:
        return max((TERMS[t].frames for t in self.OBS_LAYOUT if TERMS[t].robot_source == SENT_SOURCE), default=0)

    def observation_scale(self, name: str):
        return TERMS[name].scale(self.cfg.obs_scales)

    def observation_entries(self, names) -> list[dict]:
        """Terms `names` as deploy.json describes them: name, size, the robot's source, frame, units, scale and
        meaning."""
        return [{"name": n, "size": self.observation_size(n), "source": TERMS[n].robot_source,
                 "frame": TERMS[n].frame, "units": TERMS[n].units, "scale": self.observation_scale(n),
                 "meaning": TERMS[n].meaning} for n in names]

    def _reset_observation_state(self, env_ids):
        self.fresh[env_ids] = True

    def compute_observations(self):
        """The layout's observation, scaled and noised, its loss, the estimator history and the critic."""
        clean = torch.cat([TERMS[name].env_source(self) for name in self.OBS_LAYOUT], 1) * self.obs_scale
        clip = self.cfg.obs_scales.clip_observations
        noisy = clean
        if self.cfg.noise.add_noise:
            noisy = clean + (2 * torch.rand(clean.shape, generator=self.gen) - 1) * self.noise_scale
        # observation loss: the policy sees its previous observation again
        lost = (torch.rand(self.num_envs, generator=self.gen) < self.cfg.domain_rand.obs_loss_prob) & ~self.fresh
        self.policy_obs = torch.where(lost[:, None], self.policy_obs, noisy).clamp(-clip, clip)
        at, scale = self.obs_slices, self.observation_scale  # history terms outside the layout (acc): noiseless
        self._push_history(torch.cat([noisy[:, at[t]] if t in at else TERMS[t].env_source(self) * scale(t)
                                      for t in HISTORY_FRAME], 1))
        self.fresh[:] = False
        critic = torch.cat([clean.clamp(-clip, clip), self.base_height[:, None], *self._privileged()], 1)
        self.obs_dict = TensorDict({
            "policy": self.policy_obs,
            "critic": critic,
            "estimator_history": self.history.flatten(1),
            "estimator_target": self.base_lin_vel.clone(),
        }, batch_size=[self.num_envs])

    def _privileged(self):
        """What only the critic sees: friction, added mass and, when randomized, the joints (0-1 across ranges)."""
        if self.joint_dynamics_ranges is None:
            return self.privileged
        lo, hi = self.joint_dynamics_ranges.unbind(1)
        return (*self.privileged, (self.joint_dynamics - lo) / (hi - lo).clamp(min=1e-9))

    def _push_history(self, frame):
        """Append a [q, qdot, acc, w, g] frame to the estimator history; fresh envs fill it with the frame."""
        self.history = torch.cat([self.history[:, 1:], frame[:, None]], 1)
        self.history[self.fresh] = frame[self.fresh, None]

    # ----- quantities several tasks' rewards share ---------------------------------------------
    def _soft_limit_violation(self):
        """Summed distance [rad] of the joints beyond their soft limits."""
        return self._beyond(self.soft_dof_limits).sum(1)

    def _joint_acceleration_sq(self):
        """Summed squared joint accelerations [rad^2/s^4] over the last policy step."""
        return ((self.last_dof_vel - self.dof_vel) / self.step_dt).square().sum(1)
