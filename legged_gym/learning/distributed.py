"""train.py under torchrun: the process group (gloo on CPUs, nccl on GPUs), each rank's share of the envs and
cores, and a stop that every rank agrees on.

rsl-rl-lib runs distributed training from torchrun's WORLD_SIZE / RANK /
LOCAL_RANK: it broadcasts the networks from rank 0, all-reduces gradients and
the adaptive learning rate, and synchronizes its normalizers, but its runner
only starts nccl on `cuda:<local rank>`. `DistributedRunner` starts the
backend the learner's device needs and leaves the rest to rsl-rl. Each rank
simulates `num_envs / world_size` robots and forms its mini-batches from its own
share; averaging the gradients over ranks makes each PPO step the gradient of
a mini-batch as large as a single process's, over the union of the shares.
"""

import os
import signal
from dataclasses import dataclass
from datetime import timedelta

import torch
from rsl_rl.runners import OnPolicyRunner

from legged_gym.utils.errors import ConfigError


@dataclass(frozen=True)
class Ranks:
    rank: int = 0
    local_rank: int = 0
    world_size: int = 1
    local_world_size: int = 1

    @property
    def distributed(self) -> bool:
        return self.world_size > 1

    @property
    def main(self) -> bool:
        return self.rank == 0


def ranks_from_env() -> Ranks:
    """This process's place in the job, as torchrun sets it (one process: rank 0 of 1)."""
    env = os.environ
    world = int(env.get("WORLD_SIZE", "1"))
    return Ranks(int(env.get("RANK", "0")), int(env.get("LOCAL_RANK", "0")), world,
                 int(env.get("LOCAL_WORLD_SIZE", str(world))))


def share_work(ranks: Ranks, env_cfg, train_cfg, sim_threads_given: bool) -> None:
    """Give this rank its share of the envs (`num_envs` is the total), its own seeds and its share of the cores."""
    if not ranks.distributed:
        return
    total = env_cfg.env.num_envs
    if total % ranks.world_size:
        raise ConfigError(f"--num_envs {total} does not split evenly over {ranks.world_size} ranks; "
                          f"use a multiple of {ranks.world_size}.")
    env_cfg.env.num_envs = total // ranks.world_size
    env_cfg.env.seed += ranks.rank
    train_cfg.seed += ranks.rank
    cores = max((os.cpu_count() or 1) // ranks.local_world_size, 1)
    if not sim_threads_given:
        env_cfg.sim.threads = cores
    torch.set_num_threads(cores)


class DistributedRunner(OnPolicyRunner):
    """rsl-rl's OnPolicyRunner, with gloo for a CPU learner and nccl for `cuda:<local rank>`."""

    def _configure_multi_gpu(self) -> None:
        ranks = ranks_from_env()
        self.gpu_world_size, self.is_distributed = ranks.world_size, ranks.distributed
        self.gpu_local_rank, self.gpu_global_rank = ranks.local_rank, ranks.rank
        if not ranks.distributed:
            self.cfg["multi_gpu"] = None
            return
        self.cfg["multi_gpu"] = {"global_rank": ranks.rank, "local_rank": ranks.local_rank,
                                 "world_size": ranks.world_size}
        device = torch.device(self.device)
        if device.type == "cuda":
            if device.index != ranks.local_rank:
                raise ConfigError(f"Rank {ranks.rank} must learn on cuda:{ranks.local_rank} (its local rank), not "
                                  f"{self.device}: pass --rl_device cuda and each rank takes its own GPU.")
            torch.cuda.set_device(device)
        if not torch.distributed.is_initialized():
            torch.distributed.init_process_group(
                backend="nccl" if device.type == "cuda" else "gloo", rank=ranks.rank, world_size=ranks.world_size,
                timeout=timedelta(seconds=self.cfg.get("dist_timeout_s", 300.0)))


def end_process_group() -> None:
    """Tear the process group down, if one was started, before the interpreter exits: left to the exit, gloo's
    threads abort it (SIGABRT instead of the exit code) in about 1 in 7 ends on a lost rank, and a finished 2-rank
    job failed 2 of 3 three-job tests here."""
    if torch.distributed.is_initialized():
        torch.distributed.destroy_process_group()


class StopRequest:
    """SIGTERM (a scheduler's preemption or time limit), and under torchrun also Ctrl-C, asks training to stop;
    before each update the ranks agree whether any of them was asked, so that all stop at the same iteration."""

    def __init__(self, ranks: Ranks, device: str = "cpu"):
        self.ranks, self.device = ranks, device
        self.signal = None
        signals = (signal.SIGTERM, signal.SIGINT) if ranks.distributed else (signal.SIGTERM,)
        for sig in signals:
            signal.signal(sig, self._request)

    def _request(self, signum, frame) -> None:
        self.signal = signum

    def agreed(self) -> bool:
        if not self.ranks.distributed:
            return self.signal is not None
        flag = torch.tensor([0 if self.signal is None else int(self.signal)], device=self.device)
        torch.distributed.all_reduce(flag, op=torch.distributed.ReduceOp.MAX)
        self.signal = int(flag.item()) or None
        return self.signal is not None


class TrainingStopped(Exception):
    """Raised by the algorithm before an update when a stop was agreed; carries the signal."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum
