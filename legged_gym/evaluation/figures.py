"""The robustness report's figures: the single-leg-failure response and push success against dv."""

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


def _save(fig, plt, path: Path) -> None:
    fig.tight_layout()
    tmp = Path(path).with_name(f".{Path(path).stem}.part.png")
    fig.savefig(tmp, dpi=90)
    plt.close(fig)
    tmp.replace(path)
