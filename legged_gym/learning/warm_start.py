"""Warm start across a grown observation: a checkpoint trained on a layout that this task's extends at its end.

`train.py --resume --widen` loads, for example, go2_sata_robot's checkpoint into go2_sata_robot_sent, whose
observation appends the sent torques. The actor's and the critic's first layers get zero weights on the new
inputs, so the loaded policy and value act exactly as before and PPO learns from there how to use them. Adam's
moments widen with them: zero first moment, and the row's mean second moment, so that the first updates of a
new weight are no larger than those of its neighbours.
"""

import tempfile
from pathlib import Path

import torch

from legged_gym.utils.errors import ConfigError
from legged_gym.utils.runs import load_checkpoint


def _insert_columns(matrix: torch.Tensor, at: int, count: int, fill: torch.Tensor) -> torch.Tensor:
    return torch.cat([matrix[:, :at], fill.expand(matrix.shape[0], count), matrix[:, at:]], 1)


def _widen_moments(optimizer_state: dict, old_shape: torch.Size, at: int, count: int) -> None:
    """Adam's moments of the one parameter shaped `old_shape`."""
    matches = [s for s in optimizer_state["state"].values() if s.get("exp_avg", torch.empty(0)).shape == old_shape]
    if len(matches) != 1:
        raise ConfigError(f"The checkpoint's optimizer holds {len(matches)} parameters shaped {tuple(old_shape)}, "
                          "not one; it cannot be widened.")
    moments = matches[0]
    moments["exp_avg"] = _insert_columns(moments["exp_avg"], at, count, torch.zeros(1, 1))
    mean_sq = moments["exp_avg_sq"].mean(1, keepdim=True)
    moments["exp_avg_sq"] = _insert_columns(moments["exp_avg_sq"], at, count, mean_sq)


def widen_checkpoint(state: dict, num_obs: int, num_critic_obs: int) -> dict:
    """`state` (a checkpoint of an observation shorter by the terms appended to it) for `num_obs` policy and
    `num_critic_obs` critic inputs; the critic's extra inputs (privileged ones) follow the observation."""
    actor_w = state["actor_state_dict"]["mlp.0.weight"]
    critic_w = state["critic_state_dict"]["mlp.0.weight"]
    old, added = actor_w.shape[1], num_obs - actor_w.shape[1]
    if added <= 0 or critic_w.shape[1] + added != num_critic_obs:
        raise ConfigError(f"--widen needs a checkpoint with fewer observation inputs than this task's {num_obs} "
                          f"(critic {num_critic_obs}) and the same others; it has {old} (critic {critic_w.shape[1]}).")
    for key, weight in (("actor_state_dict", actor_w), ("critic_state_dict", critic_w)):
        state[key]["mlp.0.weight"] = _insert_columns(weight, old, added, torch.zeros(1, 1))
        if "optimizer_state_dict" in state:
            _widen_moments(state["optimizer_state_dict"], weight.shape, old, added)
    return state


def load_widened(runner, path: Path, num_obs: int, num_critic_obs: int) -> None:
    """`runner.load` of checkpoint `path` widened to this task's inputs; the file itself is left as it is."""
    try:
        state = torch.load(path, map_location="cpu", weights_only=False)
    except Exception as err:  # noqa: BLE001 - any unreadable file gets load_checkpoint's message
        raise ConfigError(f"Cannot read checkpoint {path} ({err}). Pick another with --checkpoint.") from None
    with tempfile.TemporaryDirectory() as tmp:
        widened = Path(tmp) / path.name
        torch.save(widen_checkpoint(state, num_obs, num_critic_obs), widened)
        load_checkpoint(runner, widened)
