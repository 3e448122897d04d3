"""rsl-rl's rollout storage with mini-batches gathered once per update instead of once per epoch.

`RolloutStorage.mini_batch_generator` draws one permutation and reuses the same
partition in every epoch, gathering each mini-batch again from the whole
rollout (five gathers of every field, the estimator's 363-value history
included). This storage draws the same permutation, gathers the fields the
models read once, and yields contiguous slices of it: the same mini-batches,
in the same order, from the same random stream.
"""

import torch
from rsl_rl.storage import RolloutStorage


class GatherOnceStorage(RolloutStorage):
    def __init__(self, *args, batch_groups: list[str], **kwargs):
        super().__init__(*args, **kwargs)
        self.batch_groups = batch_groups  # observation groups the mini-batches carry

    def mini_batch_generator(self, num_mini_batches: int, num_epochs: int = 8):
        size = self.num_envs * self.num_transitions_per_env // num_mini_batches
        indices = torch.randperm(num_mini_batches * size, requires_grad=False, device=self.device)
        fields = {
            "observations": self.observations.select(*self.batch_groups).flatten(0, 1),
            "actions": self.actions.flatten(0, 1),
            "values": self.values.flatten(0, 1),
            "advantages": self.advantages.flatten(0, 1),
            "returns": self.returns.flatten(0, 1),
            "old_actions_log_prob": self.actions_log_prob.flatten(0, 1),
        }
        shuffled = {name: value[indices] for name, value in fields.items()}
        params = tuple(p.flatten(0, 1)[indices] for p in self.distribution_params)
        for _ in range(num_epochs):
            for i in range(num_mini_batches):
                part = slice(i * size, (i + 1) * size)
                yield RolloutStorage.Batch(**{name: value[part] for name, value in shuffled.items()},
                                           old_distribution_params=tuple(p[part] for p in params))
