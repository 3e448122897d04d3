"""The go2_position task: legged_gym's position-based Go2, the baseline SATA is measured against.

Observation (legged_gym's 48 values, its scales and noise):
    [v (3), w (3), g (3), cmd (3), q - q_default (12), qdot (12), last action (12)]
v is the simulator's velocity in training and the fitted estimator's at
deployment, as for go2_sata (`estimator_history` is the same 11 frames). The
action is a joint-position offset for the PD actuator (`actuators/pd.py`).
Rewards are legged_gym's, each a `_reward_<name>` weighted by
`rewards.scales` x the policy period, the sum clipped at zero. Contacts come
from MuJoCo's per-body external forces: feet for the air time, thighs and
calves for the collision penalty, the base for termination.
"""

import torch

from legged_gym.envs.go2.go2_robot import Go2Robot
from legged_gym.robots import go2

CONTACT_N = 1.0  # [N] a foot or base touches above this (legged_gym)
COLLISION_N = 0.1  # [N] a penalized body collides above this (legged_gym)


class Go2Position(Go2Robot):
    def _default_joint_pos(self, joint_names, standing: bool = False):
        """legged_gym's Go2 pose, for the observation reference, the PD target at zero action and resets."""
        ip = self.cfg.init_state
        return torch.tensor(go2.pose(joint_names, {"hip": ip.hip, "thigh": ip.stand_thigh,
                                                   "rear_thigh": ip.rear_stand_thigh, "calf": ip.stand_calf}))

    # ----- buffers and contacts ----------------------------------------------------------------
    def _init_buffers(self, model):
        a = self.cfg.asset
        names = [model.body(i).name for i in range(model.nbody)]
        self.feet = [names.index(n) for n in a.foot_bodies]
        self.penalized_bodies = [i for i, n in enumerate(names) if any(p in n for p in a.penalize_contacts_on)]
        self.termination_bodies = [i for i, n in enumerate(names) if any(p in n for p in a.terminate_after_contacts_on)]
        super()._init_buffers(model)
        j = self.num_actions
        self.last_actions = torch.zeros(self.num_envs, j)
        self.feet_air_time = torch.zeros(self.num_envs, len(self.feet))
        self.last_contacts = torch.zeros(self.num_envs, len(self.feet), dtype=torch.bool)
        self.first_contact = torch.zeros_like(self.last_contacts)
        self.touchdown_air_time = torch.zeros_like(self.feet_air_time)

    def _refresh_state(self):
        super()._refresh_state()
        force = torch.tensor(self.sim.contact_forces(), dtype=torch.float32)
        self.contact_forces = torch.nan_to_num(force, 0.0, 0.0, 0.0)

    def _reset_observation_state(self, env_ids):
        super()._reset_observation_state(env_ids)
        self.last_actions[env_ids] = 0.0
        self.feet_air_time[env_ids] = 0.0
        self.last_contacts[env_ids] = False

    def check_termination(self):
        super().check_termination()
        touched = (self.contact_forces[:, self.termination_bodies].norm(dim=-1) > CONTACT_N).any(1)
        self.termination_flags["base_contact"] = touched
        self.reset_buf |= touched

    def compute_reward(self):
        self._track_feet()
        super().compute_reward()

    def _track_feet(self):
        """legged_gym's air-time bookkeeping: a touchdown is a foot in contact (this step or the last) after
        time in the air; its air time is kept for the reward, then cleared."""
        contact = self.contact_forces[:, self.feet, 2] > CONTACT_N
        touching = contact | self.last_contacts
        self.last_contacts = contact
        self.first_contact = (self.feet_air_time > 0) & touching
        self.feet_air_time += self.step_dt
        self.touchdown_air_time = self.feet_air_time * self.first_contact
        self.feet_air_time = self.feet_air_time * ~touching

    # ----- observations -------------------------------------------------------------------------
    OBS_LAYOUT = ("v", "w", "g", "cmd", "q - q_default", "qdot", "last_action")

    def compute_observations(self):
        super().compute_observations()
        self.last_actions = self.actions.clone()

    # ----- rewards (legged_gym's) ----------------------------------------------------------------
    def _reward_tracking_lin_vel(self):
        error = (self.commands[:, :2] - self.base_lin_vel[:, :2]).square().sum(1)
        return torch.exp(-error / self.cfg.rewards.tracking_sigma)

    def _reward_tracking_ang_vel(self):
        error = (self.commands[:, 2] - self.base_ang_vel[:, 2]).square()
        return torch.exp(-error / self.cfg.rewards.tracking_sigma)

    def _reward_lin_vel_z(self):
        return self.base_lin_vel[:, 2].square()

    def _reward_ang_vel_xy(self):
        return self.base_ang_vel[:, :2].square().sum(1)

    def _reward_torques(self):
        return self.actuator.tau.square().sum(1)

    def _reward_dof_acc(self):
        return self._joint_acceleration_sq()

    def _reward_feet_air_time(self):
        """Steps of more than `feet_air_time_target` seconds pay, shorter ones cost; only when told to move."""
        moving = self.commands[:, :2].norm(dim=1) > 0.1
        target = self.cfg.rewards.feet_air_time_target
        return ((self.touchdown_air_time - target) * self.first_contact).sum(1) * moving

    def _reward_collision(self):
        return (self.contact_forces[:, self.penalized_bodies].norm(dim=-1) > COLLISION_N).sum(1).float()

    def _reward_action_rate(self):
        return (self.last_actions - self.actions).square().sum(1)

    def _reward_dof_pos_limits(self):
        return self._soft_limit_violation()
