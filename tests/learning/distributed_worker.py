"""One rank of a torchrun job for tests/learning/test_distributed.py: train.py's setup and learn, then this
rank's parameters to <out>/rank<r>.pt. Not a test module."""

import sys
from pathlib import Path

import torch

from legged_gym.learning.distributed import end_process_group
from legged_gym.scripts import train


def main() -> None:
    out, argv = Path(sys.argv[1]), sys.argv[2:]
    args = train.parse_args(argv)
    runner, train_cfg, _ = train.setup(args)
    runner.learn(train_cfg.runner.max_iterations)
    alg = runner.alg
    torch.save({"actor": alg._raw_actor.state_dict(), "critic": alg._raw_critic.state_dict(),
                "estimator_optimizer": alg.estimator_optimizer.state_dict()["state"],
                "num_envs": runner.env.num_envs, "growth_step": runner.env.growth.step_count},
               out / f"rank{runner.gpu_global_rank}.pt")
    end_process_group()  # as train.main does


if __name__ == "__main__":
    main()
