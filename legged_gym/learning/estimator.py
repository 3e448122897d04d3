"""Supervised regression of SATA's velocity estimator (paper Sec. III-B), the one home of its loss.

`EstimatorPPO` calls `regress` on every rollout while training; `scripts/fit_estimator.py`
calls it on rollouts collected at deployment conditions after training.
"""

from typing import Callable, Optional

import torch


def regress(actor, optimizer, history: torch.Tensor, target: torch.Tensor, epochs: int, mini_batches: int,
            mixed_precision: bool = False, max_grad_norm: float = 1.0,
            reduce_gradients: Optional[Callable] = None) -> float:
    """Fit `actor.estimator` to the simulator's velocity by MSE; the mean loss over the steps.
    `reduce_gradients(params)` averages the gradients over ranks (distributed training) before each step."""
    n = history.shape[0]
    size = max(n // mini_batches, 1)
    device_type = history.device.type
    total, steps = 0.0, 0
    for _ in range(epochs):
        for idx in torch.randperm(n, device=history.device).split(size):
            with torch.autocast(device_type, torch.bfloat16, enabled=mixed_precision):
                prediction = actor.estimate_velocity(history[idx])
            loss = (prediction.float() - target[idx]).square().mean()
            optimizer.zero_grad()
            loss.backward()
            if reduce_gradients is not None:
                reduce_gradients(actor.estimator.parameters())
            torch.nn.utils.clip_grad_norm_(actor.estimator.parameters(), max_grad_norm)
            optimizer.step()
            total, steps = total + loss.item(), steps + 1
    # leave no gradient behind: PPO's update clips the actor's gradient norm, the estimator's parameters included
    optimizer.zero_grad(set_to_none=True)
    return total / max(steps, 1)


@torch.no_grad()
def velocity_error(actor, history: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """Per-sample estimate minus simulator velocity [m/s], (n, 3)."""
    return actor.estimate_velocity(history) - target
