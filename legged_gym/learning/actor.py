"""Actor with SATA's velocity estimator (paper Sec. III-B).

The estimator is an MLP from the 11-frame history of [q, qdot, acc, w, g] to
the base linear velocity. It lives inside the actor, so it is saved, restored
and exported with it, but PPO never trains it: `EstimatorPPO` fits it by
supervised regression. `velocity_source` picks what fills the first three
values of the actor's observation: "simulator" keeps the env's (noisy) true
velocity, the paper's training scheme; "estimate" substitutes the estimator's
output, as at deployment (and for the variant trained on the estimate).
"""

import torch
from rsl_rl.models import MLPModel
from rsl_rl.modules import MLP
from tensordict import TensorDict

VELOCITY_SOURCES = ("simulator", "estimate")


class EstimatorActor(MLPModel):
    def __init__(self, obs: TensorDict, obs_groups: dict, obs_set: str, output_dim: int,
                 estimator_hidden_dims=(256, 128), velocity_source: str = "simulator",
                 velocity_scale: float = 2.0, history_group: str = "estimator_history", **kwargs):
        super().__init__(obs, obs_groups, obs_set, output_dim, **kwargs)
        if velocity_source not in VELOCITY_SOURCES:
            raise ValueError(f"velocity_source must be one of {VELOCITY_SOURCES}, got '{velocity_source}'.")
        self.velocity_source = velocity_source
        self.velocity_scale = velocity_scale  # the env's observation scale of v
        self.history_group = history_group
        self.estimator = MLP(obs[history_group].shape[-1], 3, list(estimator_hidden_dims), "elu")

    def estimate_velocity(self, history: torch.Tensor) -> torch.Tensor:
        """Base linear velocity [m/s] in the body frame from the history."""
        return self.estimator(history)

    def get_latent(self, obs: TensorDict, masks=None, hidden_state=None) -> torch.Tensor:
        parts = [obs[group] for group in self.obs_groups]
        if self.velocity_source == "estimate":
            with torch.no_grad():
                v = self.estimate_velocity(obs[self.history_group]) * self.velocity_scale
            parts[0] = torch.cat([v, parts[0][..., 3:]], dim=-1)
        return self.obs_normalizer(torch.cat(parts, dim=-1))
