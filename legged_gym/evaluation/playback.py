"""play.py's rollout: the policy at a fixed command (or a viewer's), a summary of every robot, robot 0's traces."""

import numpy as np
import torch

from legged_gym.evaluation.gait import coherent, foot_contacts, gait_figures, plot_timeline
from legged_gym.evaluation.rollout import Falls, Observer, run_policy
from legged_gym.metrics.summary import Summary


class Recorder(Observer):
    """Every robot's summary (commanded vs achieved velocity, torque, fatigue, estimator error) and robot 0's
    traces; a viewer's keys set the command, a video or viewer follows robot 0."""

    def __init__(self, policy, summary: Summary, trace: dict, falls: Falls, video=None, viewer=None):
        self.policy, self.summary, self.trace, self.falls = policy, summary, trace, falls
        self.video, self.viewer = video, viewer

    def before(self, env, t, obs):
        if self.viewer is not None:  # keyboard commands take effect from the next observation
            env.set_fixed_commands(torch.tensor(self.viewer.command))
        with torch.no_grad():
            self.v_est = self.policy.estimate_velocity(obs["estimator_history"])
        self.true_v = env.base_lin_vel.clone()

    def after(self, env, t, actions, rewards, dones):
        self.summary.falls = self.falls.detector.count
        vel = torch.stack([env.base_lin_vel[:, 0], env.base_lin_vel[:, 1], env.base_ang_vel[:, 2]], 1)
        self.summary.add(env.commands.numpy(), vel.numpy(), env.actuator.tau.numpy(), env.actuator.zeta.numpy(),
                         (self.v_est.cpu() - self.true_v).norm(dim=1).numpy())
        for key, value in (("t", t), ("action", env.actuator.torque_request(actions[0, :3].cpu())),
                           ("tau", env.actuator.tau[0, :3]), ("qdot", env.dof_vel[0, :3]),
                           ("zeta", env.actuator.zeta[0, :3]), ("contacts", foot_contacts(env)[0]),
                           ("dt", env.step_dt)):
            self.trace.setdefault(key, []).append(np.asarray(value))
        if self.video is not None:
            self.video.maybe_capture(t)
        if self.viewer is not None:
            if not self.viewer.is_running():
                return True
            self.viewer.sync_from(env)
        return False


def play(env, policy, seconds: float, command, summary: Summary, trace: dict, video=None, viewer=None) -> None:
    """Roll the policy out for `seconds` at `command` (None: the task's sampling; a viewer's keys change it),
    filling `summary` (all robots) and `trace` (robot 0's leg, contacts), and a video or viewer if given."""
    command = viewer.command if viewer is not None else command
    if command is not None:
        env.set_fixed_commands(torch.tensor(command))
    falls = Falls(env)
    run_policy(env, policy, seconds, [falls, Recorder(policy, summary, trace, falls, video, viewer)], desc="play",
               tolerance=0.0)


def report_gait(trace: dict, path: str, command) -> str:
    """Robot 0's contact timeline after the first 2 s (standing up) as a PNG; its gait figures, to print."""
    dt = float(trace["dt"][-1])
    contacts = np.array(trace["contacts"])[int(round(2.0 / dt)):]
    if len(contacts) < 2:
        return "gait: too short a rollout after the first 2 s; use --seconds 4 or more"
    plot_timeline(contacts, dt, path, title=f"command {command}:")
    f = gait_figures(contacts, dt)
    return (f"gait: duty={','.join(f'{d:.2f}' for d in f['duty'])} diagonal_sync="
            f"{','.join(f'{s:.2f}' for s in f['diagonal_sync'])} alternation={f['alternation']:.2f} "
            f"duty_spread={f['duty_spread']:.2f} three_leg={f['three_leg']:.2f} steps_per_s={f['steps_per_s']:.2f} "
            f"coherent={coherent(f)}\nGait: {path}")
