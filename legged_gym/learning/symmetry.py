"""Left-right symmetry for rsl-rl-lib's symmetry extension (Mittal et al. 2024, arXiv 2403.04359).

The Go2 and its task are symmetric about the robot's sagittal plane: the
robot mirrored left to right, given the mirrored command, should do the
mirrored thing. `mirror_augmentation` is the `data_augmentation_func` that
rsl-rl's `Symmetry` calls: it returns each batch followed by its mirror, the
observation groups mirrored by the env (`Go2Robot.mirror`, from the
observation table) and the actions by the joints' mirror. `SymmetryCfg.mode`
picks what rsl-rl does with it: "augmentation" (PPO's loss over both halves),
"mirror_loss" (the policy mean pulled towards its own mirror), "both" or
"none". With augmentation the estimator's regression sees the mirrored
histories and velocities too.
"""

from dataclasses import dataclass
from typing import Optional

import torch
from tensordict import TensorDict

from legged_gym.utils.errors import ConfigError

MODES = ("none", "augmentation", "mirror_loss", "both")


@dataclass
class SymmetryCfg:
    mode: str = "none"  # one of MODES
    mirror_loss_coeff: float = 1.0  # the mirror loss's weight in PPO's loss ("mirror_loss", "both")

    def to_rsl_rl(self) -> Optional[dict]:
        """rsl-rl's `symmetry_cfg`, or None when off."""
        if self.mode not in MODES:
            raise ConfigError(f"train.symmetry.mode must be one of {MODES}, got '{self.mode}'.")
        if self.mode == "none":
            return None
        return {"data_augmentation_func": "legged_gym.learning.symmetry:mirror_augmentation",
                "use_data_augmentation": self.mode in ("augmentation", "both"),
                "use_mirror_loss": self.mode in ("mirror_loss", "both"),
                "mirror_loss_coeff": self.mirror_loss_coeff}


def mirror_augmentation(env, obs: Optional[TensorDict] = None, actions: Optional[torch.Tensor] = None):
    """(obs, actions) each followed by its mirror along the batch dimension; None stays None."""
    if obs is not None:
        mirrored = TensorDict({group: env.mirror(group, x) for group, x in obs.items()}, batch_size=obs.batch_size)
        obs = torch.cat([obs, mirrored], dim=0)
    if actions is not None:
        actions = torch.cat([actions, env.mirror("actions", actions)], dim=0)
    return obs, actions
