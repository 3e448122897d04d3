"""The reports' figures: robustness (single-leg-failure response, push success against dv) and the
ablation (speed test, foot-contact timelines)."""

from pathlib import Path


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def single_leg_failure(per_policy: dict, path: Path, joint_names: list[str], window_s: float = 1.0) -> None:
    """Per-leg mean |tau| and base height of one robot per policy, the failure window shaded."""
    plt = _pyplot()
    legs = [joint_names[i][:2] for i in range(0, len(joint_names), 3)]
    fig, axes = plt.subplots(2, len(per_policy), figsize=(5 * len(per_policy), 5), sharex=True, squeeze=False)
    for col, (policy, results) in enumerate(per_policy.items()):
        trace = results["single_leg_failure"][0].trace
        top, bottom = axes[0, col], axes[1, col]
        for leg, series in zip(legs, trace["tau_leg"].T):
            top.plot(trace["t"], series, label=f"{leg} leg", lw=2.0 if leg == "FL" else 1.0)
        bottom.plot(trace["t"], trace["height"], color="k")
        for ax in (top, bottom):
            ax.axvspan(trace["onset"], trace["onset"] + window_s, color="tab:red", alpha=0.15)
        top.set_title(policy)
        top.set_ylabel("mean |tau| per leg [N m]")
        bottom.set_ylabel("base height [m]")
        bottom.set_xlabel("time after the settle [s]")
    axes[0, 0].legend(fontsize=8)
    _save(fig, plt, path)


def push_success(per_policy: dict, path: Path) -> None:
    """Success rate against the push's velocity change, standing and walking, one line per policy."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, state in zip(axes, ("standing", "walking")):
        for policy, results in per_policy.items():
            rows = [r for r in results["side_push"] if r.label.endswith(state)]
            dv = [float(r.label.split()[0].split("=")[1]) for r in rows]
            ax.plot(dv, [r.success for r in rows], marker="o", label=policy)
        ax.set_title(f"side push, {state}")
        ax.set_xlabel("dv [m/s] (impulse m dv over 0.1 s)")
        ax.set_ylim(-0.05, 1.05)
    axes[0].set_ylabel("success")
    axes[0].legend(fontsize=8)
    _save(fig, plt, path)


def speed_test(rows_by_policy: dict, path: Path, speeds) -> None:
    """Cumulative reward and |vx - command| at each test speed, one group of bars per speed."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    width = 0.8 / len(rows_by_policy)
    for k, (policy, rows) in enumerate(rows_by_policy.items()):
        picked = [next(r for r in rows if r["speed"] == s) for s in speeds]
        x = [i + k * width for i in range(len(speeds))]
        axes[0].bar(x, [r["reward"] for r in picked], width, yerr=[r["reward_std"] for r in picked], label=policy)
        axes[1].bar(x, [r["vx_err"] for r in picked], width, label=policy)
    for ax, title in zip(axes, ("cumulative reward over the walk", "mean |vx - command| [m/s]")):
        ax.set_xticks([i + 0.4 - width / 2 for i in range(len(speeds))], [f"{s:g} m/s" for s in speeds])
        ax.set_title(title, fontsize=10)
    axes[0].legend(fontsize=8)
    _save(fig, plt, path)


def gait_timelines(rows_by_policy: dict, path: Path, speeds, dt: float) -> None:
    """One robot's foot contacts per policy (rows) and speed (columns); dark: on the ground."""
    from legged_gym.evaluation.gait import FEET, debounce
    plt = _pyplot()
    size = (4 * len(speeds), 1.4 * len(rows_by_policy) + 0.6)
    fig, axes = plt.subplots(len(rows_by_policy), len(speeds), figsize=size, squeeze=False)
    for i, (policy, rows) in enumerate(rows_by_policy.items()):
        for j, speed in enumerate(speeds):
            c = debounce(next(r for r in rows if r["speed"] == speed)["timeline"], dt, 0.02)[: int(round(3.0 / dt))]
            ax = axes[i, j]
            ax.imshow(c.T, aspect="auto", cmap="Greys", interpolation="nearest", extent=(0, len(c) * dt, 3.5, -0.5))
            ax.set_yticks(range(4), [f.split("_")[0] for f in FEET], fontsize=7)
            ax.set_title(f"{policy}, {speed:g} m/s", fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("time after 1 s of walking [s]", fontsize=8)
    _save(fig, plt, path)


def _save(fig, plt, path: Path) -> None:
    fig.tight_layout()
    tmp = Path(path).with_name(f".{Path(path).stem}.part.png")
    fig.savefig(tmp, dpi=90)
    plt.close(fig)
    tmp.replace(path)
