"""PPO that also fits the actor's velocity estimator and checkpoints the environment's growth step.

Each update first regresses the estimator (its own Adam, MSE to the
simulator's velocity) on the rollout just collected, then runs rsl-rl's PPO
update unchanged, over `GatherOnceStorage` (the same mini-batches, gathered once
per update and without the estimator's history). The networks' ELUs run in
place, so that autograd keeps their outputs and differentiates from them (no
exponential recomputed in the backward pass; the same function and gradient).
Mixed precision is used only where the device has native bf16 (see
precision.py). With it on, the rollout's forward passes run under the same bf16
autocast as the update (a quarter of the collection's non-physics time in fp32),
so the stored log-probabilities come from the precision that recomputes them.
With `entropy_decay="growth"` the entropy bonus is scaled by 1 - G before each
update; from `entropy_off_from_steps` (the environment's policy step) it is 0.
With symmetry augmentation (learning/symmetry.py) the estimator also
regresses the mirrored histories on the mirrored velocities.
The checkpoint gains the estimator optimizer and the environment's state (the
growth step), so a resumed run continues the same G(t) curve. Under torchrun the
estimator's gradients are averaged over ranks like PPO's, and a stop the ranks
agreed on ends training before an update.
"""

import time
from itertools import chain

import torch
from rsl_rl.algorithms import PPO
from rsl_rl.utils import resolve_optimizer
from rsl_rl.utils.utils import reduce_gradients_in_buckets

from legged_gym.learning.distributed import TrainingStopped
from legged_gym.learning.estimator import regress, velocity_error
from legged_gym.learning.precision import resolve_mixed_precision
from legged_gym.learning.storage import GatherOnceStorage
from legged_gym.utils.errors import ConfigError

ENTROPY_DECAYS = ("none", "growth")  # train.algorithm.entropy_decay


class EstimatorPPO(PPO):
    def __init__(self, actor, critic, storage, estimator_learning_rate: float = 1e-3,
                 estimator_num_epochs: int = 1, estimator_num_mini_batches: int = 4,
                 estimator_target_group: str = "estimator_target", entropy_decay: str = "none",
                 entropy_off_from_steps: int | None = None, **kwargs):
        kwargs["use_mixed_precision"] = resolve_mixed_precision(kwargs.get("use_mixed_precision", False),
                                                                kwargs.get("device", "cpu"))
        super().__init__(actor, critic, storage, **kwargs)
        if entropy_decay not in ENTROPY_DECAYS:
            raise ConfigError(f"train.algorithm.entropy_decay must be one of {ENTROPY_DECAYS}, got '{entropy_decay}'.")
        if entropy_off_from_steps is not None and entropy_off_from_steps < 0:
            raise ConfigError(f"train.algorithm.entropy_off_from_steps counts policy steps and must be >= 0 (or null), "
                              f"got {entropy_off_from_steps}.")
        self.entropy_decay = entropy_decay
        self.entropy_off_from_steps = entropy_off_from_steps
        self.entropy_coef_start = self.entropy_coef
        for module in chain(actor.modules(), critic.modules()):
            if isinstance(module, torch.nn.ELU):
                module.inplace = True
        self.env = None  # set by construct_algorithm: its state goes into checkpoints
        estimator = self._raw_actor.estimator
        skip = {id(p) for p in estimator.parameters()}
        ppo_params = [p for p in chain(self._raw_actor.parameters(), self._raw_critic.parameters()) if id(p) not in skip]
        self.optimizer = resolve_optimizer(kwargs.get("optimizer", "adam"))(ppo_params, lr=self.learning_rate)
        self.estimator_optimizer = torch.optim.Adam(estimator.parameters(), lr=estimator_learning_rate)
        self.estimator_num_epochs = estimator_num_epochs
        self.estimator_num_mini_batches = estimator_num_mini_batches
        self.estimator_target_group = estimator_target_group
        self.stop_request = None  # a StopRequest, set by train.py: checked before each update
        self.reduce_seconds = 0.0  # spent all-reducing gradients in the last update (distributed training)

    @staticmethod
    def construct_algorithm(obs, env, cfg, device):
        alg = PPO.construct_algorithm(obs, env, cfg, device)
        alg.env = env
        alg.storage = GatherOnceStorage("rl", env.num_envs, cfg["num_steps_per_env"], obs, [env.num_actions],
                                        device, batch_groups=alg._batch_groups())
        return alg

    def act(self, obs):
        with torch.autocast(torch.device(self.device).type, torch.bfloat16, enabled=self.use_mixed_precision):
            return super().act(obs)

    def update(self) -> dict:
        if self.stop_request is not None and self.stop_request.agreed():
            raise TrainingStopped(self.stop_request.signal)
        self.reduce_seconds = 0.0
        if self.env is not None:
            self.entropy_coef = self._entropy_coef()
        estimator_losses = self._update_estimator()
        losses = super().update()
        losses.update(estimator_losses)
        if self.entropy_decay != "none" or self.entropy_off_from_steps is not None:
            losses["entropy_coef"] = self.entropy_coef  # TensorBoard: Loss/entropy_coef
        return losses

    def _entropy_coef(self) -> float:
        """This update's entropy bonus: entropy_coef, x (1 - G) with the growth decay, 0 once switched off."""
        if self.entropy_off_from_steps is not None and self.env.policy_step >= self.entropy_off_from_steps:
            return 0.0
        if self.entropy_decay == "growth":
            return self.entropy_coef_start * (1.0 - self.env.G)
        return self.entropy_coef_start

    def _batch_groups(self) -> list[str]:
        """The observation groups actor and critic read in the PPO update."""
        actor = self._raw_actor
        groups = [*actor.obs_groups, *self._raw_critic.obs_groups]
        if actor.velocity_source == "estimate":
            groups.append(actor.history_group)
        return list(dict.fromkeys(groups))

    def _update_estimator(self) -> dict:
        actor = self._raw_actor
        obs = self.storage.observations.flatten(0, 1)
        history, target = obs[actor.history_group], obs[self.estimator_target_group]
        n = history.shape[0]
        if self.symmetry is not None and self.symmetry.use_data_augmentation:
            history = torch.cat([history, self.env.mirror(actor.history_group, history)])
            target = torch.cat([target, self.env.mirror(self.estimator_target_group, target)])
        loss = regress(actor, self.estimator_optimizer, history, target, self.estimator_num_epochs,
                       self.estimator_num_mini_batches, self.use_mixed_precision, self.max_grad_norm,
                       self._reduce_gradients if self.is_multi_gpu else None)
        error = velocity_error(actor, history[:n], target[:n]).norm(dim=-1).mean().item()
        return {"estimator": loss, "estimator_velocity_error_mps": error}

    def reduce_parameters(self) -> None:
        start = time.perf_counter()
        super().reduce_parameters()
        self.reduce_seconds += time.perf_counter() - start

    def _reduce_gradients(self, params) -> None:
        """The estimator's gradients averaged over ranks, as rsl-rl averages PPO's."""
        start = time.perf_counter()
        reduce_gradients_in_buckets(params, self.gpu_world_size, self.grad_reduce_bucket_mb)
        self.reduce_seconds += time.perf_counter() - start

    def save(self) -> dict:
        saved = super().save()
        saved["estimator_optimizer_state_dict"] = self.estimator_optimizer.state_dict()
        if self.env is not None:
            saved["env_state"] = self.env.state_dict()
        return saved

    def load(self, loaded_dict: dict, load_cfg: dict | None, strict: bool) -> bool:
        resumed = super().load(loaded_dict, load_cfg, strict)
        if load_cfg is None or load_cfg.get("optimizer", True):
            if "estimator_optimizer_state_dict" in loaded_dict:
                self.estimator_optimizer.load_state_dict(loaded_dict["estimator_optimizer_state_dict"])
        if self.env is not None and "env_state" in loaded_dict and (load_cfg is None or load_cfg.get("iteration", True)):
            self.env.load_state_dict(loaded_dict["env_state"])
        return resumed
