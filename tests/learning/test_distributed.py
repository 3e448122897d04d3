"""train.py under torchrun on this machine's CPUs (gloo): ranks stay identical, only rank 0 saves, SIGTERM
stops every rank at the same iteration, and a lost rank ends the job with a clear message."""

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch

from legged_gym.learning.distributed import Ranks, share_work
from legged_gym.envs import task_registry
from legged_gym.utils.errors import ConfigError

WORKER = Path(__file__).with_name("distributed_worker.py")
TRAIN = Path(__file__).parents[2] / "legged_gym" / "scripts" / "train.py"
SMALL = ["--task=go2_sata", "--num_envs", "32", "--set", "terrain.mesh_type=plane",
         "--set", "train.runner.torch_compile_mode=null", "--set", "train.runner.num_steps_per_env=8"]


def torchrun(*args, ranks=2):
    return [sys.executable, "-m", "torch.distributed.run", "--standalone", f"--nproc_per_node={ranks}", *args]


def test_num_envs_is_the_total_and_each_rank_gets_its_share_and_seed():
    env_cfg, train_cfg = task_registry.get_env_cfg("go2_sata"), task_registry.get_train_cfg("go2_sata")
    share_work(Ranks(rank=1, local_rank=1, world_size=2, local_world_size=2), env_cfg, train_cfg,
               sim_threads_given=False)
    assert env_cfg.env.num_envs == 2048 and env_cfg.env.seed == 2 and train_cfg.seed == 2
    assert env_cfg.sim.threads == max((os.cpu_count() or 1) // 2, 1)
    with pytest.raises(ConfigError, match="does not split evenly over 3 ranks"):
        share_work(Ranks(world_size=3, local_world_size=3), env_cfg, train_cfg, sim_threads_given=True)


def test_two_cpu_ranks_end_identical_and_rank_0_saves_one_resumable_checkpoint(tmp_path):
    logs = tmp_path / "logs"
    done = subprocess.run(torchrun(str(WORKER), str(tmp_path), *SMALL, "--max_iterations", "2",
                                   "--log_root", str(logs)), capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    r0, r1 = (torch.load(tmp_path / f"rank{r}.pt") for r in (0, 1))
    assert r0["num_envs"] == r1["num_envs"] == 16
    for part in ("actor", "critic"):  # the estimator is part of the actor
        for name, value in r0[part].items():
            assert torch.equal(value, r1[part][name]), f"{part}.{name} differs between ranks"
    for key, state in r0["estimator_optimizer"].items():
        assert torch.equal(state["exp_avg"], r1["estimator_optimizer"][key]["exp_avg"])
    runs = list((logs / "go2_sata").iterdir())
    assert len(runs) == 1 and sorted(p.name for p in runs[0].glob("model_*.pt")) == ["model_0.pt", "model_1.pt"]
    resumed = subprocess.run(torchrun(str(TRAIN), *SMALL, "--max_iterations", "1", "--log_root", str(logs),
                                      "--resume"), capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stdout[-3000:] + resumed.stderr[-3000:]
    assert "Resumed from" in resumed.stdout and "at iteration 1" in resumed.stdout


def _wait_for(proc, text: str, timeout_s: float = 120) -> str:
    seen, deadline = "", time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        seen += line
        if text in line:
            return seen
        if not line and proc.poll() is not None:
            break
    raise AssertionError(f"never saw {text!r}:\n{seen[-3000:]}")


def test_a_finished_torchrun_job_exits_0_with_its_run_saved(tmp_path):
    """train.py tears the process group down itself: left to the interpreter's exit, gloo's threads aborted it
    (SIGABRT, the job failed) in 2 of 3 runs of this test."""
    for attempt in range(3):
        logs = tmp_path / f"logs{attempt}"
        done = subprocess.run(torchrun(str(TRAIN), *SMALL, "--max_iterations", "1", "--log_root", str(logs)),
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
        assert "Run saved in" in done.stdout and list((logs / "go2_sata").glob("*/model_*.pt"))


def test_sigterm_saves_the_current_iteration_on_every_rank_and_exits(tmp_path):
    logs = tmp_path / "logs"
    job = subprocess.Popen(torchrun(str(TRAIN), *SMALL, "--max_iterations", "500", "--log_root", str(logs)),
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        _wait_for(job, "Learning iteration 2/")
        os.killpg(job.pid, signal.SIGTERM)  # as a scheduler stops a job: every process of it
        out = job.communicate(timeout=120)[0]
    finally:
        if job.poll() is None:
            os.killpg(job.pid, signal.SIGKILL)
    assert "Stopped by SIGTERM: saved" in out, out[-3000:]
    saved = [p.name for p in (logs / "go2_sata").glob("*/model_*.pt")]
    assert any(name != "model_0.pt" for name in saved), saved


def test_sigterm_in_one_process_saves_like_ctrl_c(tmp_path):
    logs = tmp_path / "logs"
    job = subprocess.Popen([sys.executable, str(TRAIN), *SMALL, "--max_iterations", "500", "--log_root", str(logs)],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        _wait_for(job, "Learning iteration 2/")
        job.send_signal(signal.SIGTERM)
        out = job.communicate(timeout=120)[0]
    finally:
        job.kill()
    assert job.returncode == 128 + signal.SIGTERM and "Stopped by SIGTERM: saved" in out, out[-3000:]


def test_a_lost_rank_ends_the_job_with_a_clear_message_not_a_hang(tmp_path):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    base = {**os.environ, "WORLD_SIZE": "2", "LOCAL_WORLD_SIZE": "2", "MASTER_ADDR": "127.0.0.1",
            "MASTER_PORT": str(port)}
    args = [sys.executable, str(TRAIN), *SMALL, "--max_iterations", "500", "--log_root", str(tmp_path),
            "--set", "train.runner.dist_timeout_s=30"]
    ranks = [subprocess.Popen(args, env={**base, "RANK": str(r), "LOCAL_RANK": str(r)}, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True) for r in (0, 1)]
    try:
        _wait_for(ranks[0], "Learning iteration 1/")
        ranks[1].kill()
        start = time.monotonic()
        out = ranks[0].communicate(timeout=120)[0]
    finally:
        for r in ranks:
            r.kill()
    assert ranks[0].returncode == 1 and "lost the other ranks" in out, f"rc {ranks[0].returncode}\n{out[-3000:]}"
    assert time.monotonic() - start < 60
