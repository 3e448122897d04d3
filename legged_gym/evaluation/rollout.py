"""The one rollout loop of the evaluations (play, the protocol, the robustness suite): a policy stepped in an
env, with observers around each step. An observer keeps its own figures; the loop keeps time and progress.
"""

import torch

from legged_gym.metrics.falls import FallDetector
from legged_gym.utils.progress import progress


class Observer:
    """Hooks around each policy step; `t` [s] counts from the rollout's start (negative during a settle)."""

    def before(self, env, t: float, obs) -> None:
        """Before the step at time t: set commands, apply a disturbance, read what the policy is about to see."""

    def after(self, env, t: float, actions: torch.Tensor, rewards: torch.Tensor, dones: torch.Tensor) -> bool:
        """After the step that ended at time t; True stops the rollout."""
        return False


class Falls(Observer):
    """The fall rule (`metrics/falls.py`) over the whole rollout, at the env's control rate of each step."""

    def __init__(self, env):
        self.detector = FallDetector(env.num_envs)

    def after(self, env, t, actions, rewards, dones):
        self.detector.update(env.base_height.numpy(), env.termination_flags["flipped"].numpy(), env.step_dt)
        return False


def run_policy(env, policy, seconds: float, observers, start: float = 0.0, desc: str = "rollout",
            tolerance: float = 1e-9) -> float:
    """Steps from `start` until `seconds` (less `tolerance`, so that summed steps do not run one over), every
    observer's hooks around each; the time it stopped at."""
    obs, t = env.get_observations(), start
    bar = progress(seconds - start, desc)
    while t < seconds - tolerance:
        for observer in observers:
            observer.before(env, t, obs)
        with torch.no_grad():
            actions = policy(obs)
            obs, rewards, dones, _ = env.step(actions)
        t += env.step_dt
        bar.update(env.step_dt)
        if any([observer.after(env, t, actions, rewards, dones) for observer in observers]):  # each one runs
            break
    bar.close()
    return t
