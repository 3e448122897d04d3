"""Actuation latency: what the controller sends reaches the motors some physics substeps later, per robot.

A real Go2 reads its state, computes and sends the command over DDS, and the
motor driver applies it one or more 5 ms substeps after the reading; a policy
trained with the command applied at once falls at 15 ms. `Delay` is a ring
buffer over substeps: the value pushed at substep t comes out at t + d, with
each robot's own d (resampled at its reset); before the first value a robot
has pushed, it gets the fill (zeros: no torque, or the PD law's default pose).
The same buffer answers what was sent at the last few substeps (`recent`): the
commands still in flight, which a policy may observe.
"""

from dataclasses import dataclass
from typing import Optional

import torch


@dataclass
class LatencyCfg:
    # actuation latency d ~ U{lo..hi} physics substeps (5 ms each), per robot, drawn at every reset;
    # (0, 0): the command reaches the motors in the substep that read the state (the paper's training)
    substeps: tuple[int, int] = (0, 0)
    # a curriculum: the range's upper end rises from lo to hi in equal steps over this many policy steps of
    # training (24 per iteration), counted from the run's first step and saved in its checkpoints; 0: all at once
    ramp_steps: int = 0
    # policy steps of training before the ramp starts (the range's lower end until then)
    ramp_start_steps: int = 0
    # the range the policy was trained with, when it is evaluated at another (deploy.json records it); None: substeps
    trained: Optional[tuple[int, int]] = None


def ramped_upper(lo: int, hi: int, ramp_steps: int, step: int, start: int = 0) -> int:
    """The latency range's upper end `step` policy steps into training: lo until `start`, then rising to hi over
    `ramp_steps`."""
    if step < start:
        return lo
    if ramp_steps <= 0 or step - start >= ramp_steps:
        return hi
    return lo + (hi - lo) * (step - start) // ramp_steps


class Delay:
    """`(num_envs, width)` values, each robot's `delay` substeps late; `delay` 0 passes them through unchanged.
    `keep`: how many of the newest values `recent` must be able to return."""

    def __init__(self, num_envs: int, width: int, max_delay: int, keep: int = 0):
        self.buffer = torch.zeros(max(max_delay + 1, keep), num_envs, width)
        self.delay = torch.zeros(num_envs, dtype=torch.long)
        self.rows = torch.arange(num_envs)
        self.head = 0

    @property
    def max_delay(self) -> int:
        return self.buffer.shape[0] - 1

    def reset(self, env_ids: torch.Tensor, delay: torch.Tensor) -> None:
        """Robots `env_ids` start over with their new `delay` and nothing in flight."""
        if (delay > self.max_delay).any() or (delay < 0).any():
            raise ValueError(f"delays must lie in 0..{self.max_delay}, got {delay.tolist()}")
        self.buffer[:, env_ids] = 0.0
        self.delay[env_ids] = delay

    def __call__(self, value: torch.Tensor) -> torch.Tensor:
        """Push this substep's value; what reaches the motors now."""
        if self.max_delay == 0:
            return value
        self.head = (self.head + 1) % self.buffer.shape[0]
        self.buffer[self.head] = value
        return self.buffer[(self.head - self.delay) % self.buffer.shape[0], self.rows]

    def recent(self, count: int) -> torch.Tensor:
        """`(num_envs, count, width)`: the values pushed at the last `count` substeps, newest first; zeros for
        substeps before a robot's reset."""
        if count > self.buffer.shape[0] or self.max_delay == 0:
            raise ValueError(f"this Delay keeps {self.buffer.shape[0] if self.max_delay else 0} values, not {count}")
        rows = (self.head - torch.arange(count)) % self.buffer.shape[0]
        return self.buffer[rows].transpose(0, 1)
