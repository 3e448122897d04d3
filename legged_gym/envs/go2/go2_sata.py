"""The go2_sata task: SATA's 60-value observation, estimator history and its 9 reward terms.

Observation (paper Sec. III-B), scaled and noised as in legged_gym:
    [v (3), w (3), g (3), q - q_default (12), qdot (12), cmd (3), tau (12), zeta (12)]
v is the simulator's velocity here; at deployment an estimator supplies it from
the `estimator_history` group (11 frames of [q, qdot, acc, w, g]).
Rewards (Tables I and II) in the paper's growth-adjusted form; `rewards.form =
"release"` switches tracking-x and the base-height posture part to the forms of
the authors' release (see docs/reproducing_sata.md).
"""

import torch

from legged_gym.envs.go2.go2_robot import Go2Robot
from legged_gym.robots import go2
from legged_gym.utils.errors import ConfigError


class Go2Sata(Go2Robot):
    def _default_joint_pos(self, joint_names, standing: bool = False):
        ip = self.cfg.init_state
        thigh, calf = (ip.stand_thigh, ip.stand_calf) if standing else (ip.thigh, ip.calf)
        return torch.tensor(go2.pose(joint_names, {"hip": ip.hip, "thigh": thigh, "calf": calf}))

    OBS_LAYOUT = ("v", "w", "g", "q - q_default", "qdot", "cmd", "tau", "zeta")

    def _init_buffers(self, model):
        if self.cfg.rewards.form not in ("paper", "release"):
            raise ConfigError(f"rewards.form must be 'paper' or 'release', got '{self.cfg.rewards.form}'.")
        super()._init_buffers(model)

    # ----- rewards: phi(x) = exp(-4 |x|); weights x dt come from the config -----------------------
    def _phi(self, x):
        return torch.exp(-self.cfg.rewards.tracking_sharpness * x.abs())

    def _reward_tracking_x(self):
        G, vx, cmd = self.G, self.base_lin_vel[:, 0], self.commands[:, 0]
        vmid = sum(self.cfg.commands.lin_vel_x) / 2
        if self.cfg.rewards.form == "release":
            return self._phi(vx - vmid * max(1 - 2 * G, 0.0) - cmd * min(2 * G, 1.0))
        return self._phi(vx - vmid) * (1 - G) + self._phi(vx - cmd) * (1 + G)

    def _reward_tracking_y(self):
        return self._phi(self.base_lin_vel[:, 1] - self.commands[:, 1]) * self.G

    def _reward_tracking_yaw(self):
        return self._phi(self.base_ang_vel[:, 2] - self.commands[:, 2]) * self.G

    def _reward_base_height(self):
        G, gx = self.G, self.projected_gravity[:, 0]
        height = torch.clamp(self.base_height, max=self.cfg.rewards.base_height_target) * (1 + G)
        if self.cfg.rewards.form == "release":
            return height - torch.clamp(gx, min=min(0.0, -0.2 * (1.5 - 2 * G)))
        return height - torch.clamp(gx, min=-min(0.0, 0.2 * (1.5 - 2 * G)))

    def _reward_roll(self):
        return self.projected_gravity[:, 1].abs()

    def _reward_vertical_vel(self):
        return self.base_lin_vel[:, 2].square()

    def _reward_joint_limits(self):
        return self._soft_limit_violation()

    def _reward_fatigue(self):
        return (self.actuator.zeta * (self.actions * self.cfg.actuator.kappa).abs()).sum(1)

    def _reward_joint_acc(self):
        return self._joint_acceleration_sq()


class Go2SataSent(Go2Sata):
    """Not the paper: SATA's observation plus the torques sent at the last 5 substeps (`tau_sent`, 60 values).
    Under actuation latency the paper's observation shows only the newest torque, not the ones still on their
    way to the motors, so one gait must serve every latency; this observation shows them."""

    OBS_LAYOUT = Go2Sata.OBS_LAYOUT + ("tau_sent",)
