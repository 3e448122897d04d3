"""What one training iteration costs against what it must cost: rsl-rl's own timings and a matrix-product floor.

`time_iterations` runs the runner's unmodified `learn` and keeps its collection
and learning times per iteration. `record_matmuls` lists every matrix product a
piece of code runs (operator, operand shapes, strides and dtypes, as dispatched
to ATen) and `replay_matmuls` times those products alone on fresh operands: the
floor that no implementation of the same network, batch and precision can beat
on this CPU.
"""

import time
from statistics import median

import torch
from torch.utils._python_dispatch import TorchDispatchMode

_MATMULS = {torch.ops.aten.mm.default, torch.ops.aten.addmm.default, torch.ops.aten.bmm.default,
            torch.ops.aten.baddbmm.default}


def time_iterations(runner, warmup: int, measured: int) -> tuple[float, float, float]:
    """Median collection, learning and gradient all-reduce seconds (the latter part of learning; 0 in one
    process) over `measured` iterations after `warmup` (compilation)."""
    times = []
    log = runner.logger.log

    def keep(**kwargs):
        times.append((kwargs["collect_time"], kwargs["learn_time"], getattr(runner.alg, "reduce_seconds", 0.0)))

    runner.logger.log = keep
    try:
        runner.learn(warmup + measured, init_at_random_ep_len=True)
    finally:
        runner.logger.log = log
    kept = times[warmup:]
    return tuple(median(t[i] for t in kept) for i in range(3))


class _Recorder(TorchDispatchMode):
    def __init__(self):
        super().__init__()
        self.calls = []

    def __torch_dispatch__(self, func, types, args=(), kwargs=None):
        if func in _MATMULS:
            operands = tuple((a.shape, a.stride(), a.dtype) if isinstance(a, torch.Tensor) else a for a in args)
            self.calls.append((func, operands))
        return func(*args, **(kwargs or {}))


def record_matmuls(fn) -> list:
    """Run `fn()` eagerly and return the matrix products it dispatched, in order."""
    with _Recorder() as recorder:
        fn()
    return recorder.calls


def matmul_flops(calls: list) -> float:
    """Floating-point operations of the recorded products (2 per multiply-add)."""
    total = 0.0
    for func, operands in calls:
        a, b = operands[-2][0], operands[-1][0]
        batch = a[0] if len(a) == 3 else 1
        total += 2.0 * batch * a[-2] * a[-1] * b[-1]
    return total


def replay_matmuls(calls: list, repeats: int = 3) -> float:
    """Seconds the recorded products take alone (best of `repeats`), on random operands of the same layout."""
    gen = torch.Generator().manual_seed(0)

    def make(spec):
        if not isinstance(spec, tuple):
            return spec
        shape, stride, dtype = spec
        size = 1 + sum((n - 1) * s for n, s in zip(shape, stride))
        return torch.randn(size, generator=gen).to(dtype).as_strided(shape, stride)

    prepared = [(func, [make(spec) for spec in operands]) for func, operands in calls]
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        for func, args in prepared:
            func(*args)
        best = min(best, time.perf_counter() - start)
    return best
