"""What one training iteration costs against what it must cost: rsl-rl's own timings and its floors.

`time_iterations` runs the runner's unmodified `learn` and keeps its collection
and learning times per iteration. `RolloutPhysics` records the physics of the
last rollout (the batch's state before it, each substep's controls) and replays
it with nothing but `Batch.step()`: the same robots, models, contacts and solver
warm start, so the floor is the rollout's own physics. `record_matmuls` lists
every matrix product a piece of code runs (operator, operand shapes, strides and
dtypes, as dispatched to ATen) and `replay_matmuls` times those products alone
on fresh operands: the floor that no implementation of the same network, batch
and precision can beat on this CPU. `elementwise_floor` times what the products
leave: each hidden layer's ELU forward, and its backward with the bias gradient,
as fused compiled kernels on fresh bf16 tensors. That work reads and writes
every activation and is bound by memory bandwidth, not arithmetic; a CPU
training step cannot fold it into the products.
"""

import time
from statistics import median

import numpy as np
import torch
from torch.utils._python_dispatch import TorchDispatchMode

_MATMULS = {torch.ops.aten.mm.default, torch.ops.aten.addmm.default, torch.ops.aten.bmm.default,
            torch.ops.aten.baddbmm.default}


def time_iterations(runner, warmup: int, measured: int, after_each=None) -> tuple[float, float, float]:
    """Median collection, learning and gradient all-reduce seconds (the latter part of learning; 0 in one
    process) over `measured` iterations after `warmup` (compilation); `after_each()` runs after every one."""
    times = []
    log = runner.logger.log

    def keep(**kwargs):
        times.append((kwargs["collect_time"], kwargs["learn_time"], getattr(runner.alg, "reduce_seconds", 0.0)))
        if after_each is not None:
            after_each()

    runner.logger.log = keep
    try:
        runner.learn(warmup + measured, init_at_random_ep_len=True)
    finally:
        runner.logger.log = log
    kept = times[warmup:]
    return tuple(median(t[i] for t in kept) for i in range(3))


class RolloutPhysics:
    """Wraps a BatchSim's `step` to record each rollout's physics; `replay` times the last one.

    Robots the env reset during the rollout are not reset in the replay (they go on from where they
    were with the controls meant for their new state), a few percent of the substeps at most."""

    def __init__(self, sim):
        self.sim, self._step = sim, sim.step
        self.start, self.controls, self.last = None, [], None
        sim.step = self._recording_step

    def _recording_step(self):
        if self.start is None:
            self.start = self.sim.batch.state.copy()
        self.controls.append(self.sim.ctrl.copy())
        return self._step()

    def end_rollout(self) -> None:
        """Called between iterations: what was recorded since the last call is the last rollout."""
        self.last = (self.start, self.controls, self.sim.batch.state.copy())
        self.start, self.controls = None, []

    @property
    def substeps(self) -> int:
        """Substeps of the last rollout."""
        return len(self.last[1])

    def replay(self) -> tuple[float, float]:
        """Seconds of `Batch.step()` alone for the last rollout's substeps from its start state, and the
        share of robots whose replay ended where the rollout did (those not reset on the way); the
        batch's state is put back afterwards."""
        self.sim.step = self._step
        start, controls, end = self.last
        batch, now = self.sim.batch, self.sim.batch.state.copy()
        batch.state[:] = start
        seconds = 0.0
        for ctrl in controls:
            self.sim.ctrl[:] = ctrl
            t = time.perf_counter()
            batch.step()
            seconds += time.perf_counter() - t
        same = np.isclose(batch.state, end, rtol=1e-6, atol=1e-9).all(1).mean()
        batch.state[:] = now
        return seconds, float(same)


def hidden_layers(module: torch.nn.Module) -> list[int]:
    """Widths of the Linear layers an ELU follows, in `module` and its children."""
    layers = [m for _, m in module.named_modules(remove_duplicate=False) if not list(m.children())]
    return [a.out_features for a, b in zip(layers, layers[1:])
            if isinstance(a, torch.nn.Linear) and isinstance(b, torch.nn.ELU)]


def _elu_forward(z):
    return torch.nn.functional.elu(z)


def _elu_backward(grad, out):
    """ELU's gradient from its output (as an in-place ELU is differentiated) and the bias gradient."""
    g = torch.where(out > 0, grad, grad * (out.float() + 1).to(grad.dtype))
    return g, g.float().sum(0)


def elementwise_floor(work: list[tuple[int, list[int], int]], compiled: bool, dtype=torch.bfloat16,
                      repeats: int = 3) -> float:
    """Seconds of the hidden layers' ELU forward and backward alone, compiled or eager as the update
    runs; `work` lists (rows, widths, steps): `steps` mini-batch steps of `rows` samples through hidden
    layers of `widths`."""
    forward, backward = ((torch.compile(_elu_forward, dynamic=True), torch.compile(_elu_backward, dynamic=True))
                         if compiled else (_elu_forward, _elu_backward))
    gen = torch.Generator().manual_seed(0)
    tensors = {(rows, w): [torch.randn(rows, w, generator=gen).to(dtype) for _ in range(2)]
               for rows, widths, _ in work for w in widths}
    for z, grad in tensors.values():  # compile outside the timing
        backward(grad, forward(z))
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        for rows, widths, steps in work:
            for _ in range(steps):
                for w in widths:
                    z, grad = tensors[(rows, w)]
                    backward(grad, forward(z))
        best = min(best, time.perf_counter() - start)
    return best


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
