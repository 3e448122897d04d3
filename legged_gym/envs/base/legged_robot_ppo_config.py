"""Training configuration: PPO with the paper's hyperparameters (legged_gym's), and the estimator.

`to_rsl_rl` turns it into the dict rsl-rl-lib's OnPolicyRunner reads; the
custom pieces plug in through `class_name` strings, rsl-rl itself is unmodified.
"""

from dataclasses import dataclass, field
from typing import Optional

from legged_gym.learning.actor import VELOCITY_SOURCES
from legged_gym.learning.symmetry import SymmetryCfg
from legged_gym.utils.errors import ConfigError


@dataclass
class PolicyCfg:
    actor_hidden_dims: tuple[int, ...] = (512, 256, 128)
    critic_hidden_dims: tuple[int, ...] = (512, 256, 128)
    activation: str = "elu"
    init_noise_std: float = 1.0
    std_range: tuple[float, float] = (1e-6, 1e6)  # rsl-rl clamps the action std to this range
    obs_normalization: bool = False


@dataclass
class EstimatorCfg:
    hidden_dims: tuple[int, ...] = (256, 128)  # the paper does not give the estimator's size
    learning_rate: float = 1e-3
    num_epochs: int = 1
    num_mini_batches: int = 4
    # what the actor sees as v while training: the simulator's (paper) or the estimate (variant);
    # deployment (play, export, evaluation) always uses the estimate
    train_velocity_source: str = "simulator"


@dataclass
class AlgorithmCfg:
    num_learning_epochs: int = 5
    num_mini_batches: int = 4
    clip_param: float = 0.2
    entropy_coef: float = 0.01
    # "none" (the paper): the bonus is entropy_coef throughout. "growth": entropy_coef x (1 - G), fading as the
    # capacity grows. SATA's tanh makes action noise past saturation free, so a constant bonus keeps inflating
    # the std (1.0 to 4.65 over 1,200 iterations) while rough ground gets worse (docs/training.md)
    entropy_decay: str = "none"
    # from this policy step (24 per iteration) on, no bonus at all: the std shrinks back once the gait is learned
    entropy_off_from_steps: Optional[int] = None
    value_loss_coef: float = 1.0
    use_clipped_value_loss: bool = True
    learning_rate: float = 1e-3
    schedule: str = "adaptive"
    desired_kl: float = 0.01
    gamma: float = 0.99
    lam: float = 0.95
    max_grad_norm: float = 1.0
    # bf16 autocast in the update: 2.1x faster learning than fp32 on an AMX-BF16 CPU; used only where the
    # device has native bf16 (learning/precision.py), fp32 elsewhere
    use_mixed_precision: bool = True


@dataclass
class RunnerCfg:
    num_steps_per_env: int = 24
    max_iterations: int = 3000
    save_interval: int = 50
    experiment_name: str = ""  # empty: the task name
    run_name: str = ""
    dist_timeout_s: float = 300.0  # torchrun: a collective that waits this long for a lost rank fails the job
    # torch.compile of actor and critic: ~40 s of compilation, then ~12% faster learning on CPU; null: off
    torch_compile_mode: Optional[str] = "default"
    logger: str = "tensorboard"


@dataclass
class LeggedRobotPPOCfg:
    runner: RunnerCfg = field(default_factory=RunnerCfg)
    algorithm: AlgorithmCfg = field(default_factory=AlgorithmCfg)
    policy: PolicyCfg = field(default_factory=PolicyCfg)
    estimator: EstimatorCfg = field(default_factory=EstimatorCfg)
    symmetry: SymmetryCfg = field(default_factory=SymmetryCfg)  # left-right mirroring (learning/symmetry.py)
    seed: int = 1

    def to_rsl_rl(self, velocity_scale: float, velocity_source: Optional[str] = None) -> dict:
        """The OnPolicyRunner dict; `velocity_source` overrides the training one (deployment: "estimate")."""
        p, e, a, r = self.policy, self.estimator, self.algorithm, self.runner
        if e.train_velocity_source not in VELOCITY_SOURCES:
            raise ConfigError(f"train.estimator.train_velocity_source must be one of {VELOCITY_SOURCES}, "
                              f"got '{e.train_velocity_source}'.")
        return {
            "num_steps_per_env": r.num_steps_per_env,
            "save_interval": r.save_interval,
            "run_name": r.run_name,
            "dist_timeout_s": r.dist_timeout_s,
            "logger": r.logger,
            "torch_compile_mode": r.torch_compile_mode,
            "obs_groups": {"actor": ["policy"], "critic": ["critic"]},
            "algorithm": {
                "class_name": "legged_gym.learning.ppo:EstimatorPPO",
                **vars(a),
                "estimator_learning_rate": e.learning_rate,
                "estimator_num_epochs": e.num_epochs,
                "estimator_num_mini_batches": e.num_mini_batches,
                "symmetry_cfg": self.symmetry.to_rsl_rl(),
            },
            "actor": {
                "class_name": "legged_gym.learning.actor:EstimatorActor",
                "hidden_dims": list(p.actor_hidden_dims),
                "activation": p.activation,
                "obs_normalization": p.obs_normalization,
                "estimator_hidden_dims": list(e.hidden_dims),
                "velocity_source": velocity_source or e.train_velocity_source,
                "velocity_scale": velocity_scale,
                "distribution_cfg": {
                    "class_name": "rsl_rl.modules:GaussianDistribution",
                    "init_std": p.init_noise_std,
                    "std_range": list(p.std_range),
                },
            },
            "critic": {
                "class_name": "rsl_rl.models:MLPModel",
                "hidden_dims": list(p.critic_hidden_dims),
                "activation": p.activation,
                "obs_normalization": p.obs_normalization,
            },
        }
