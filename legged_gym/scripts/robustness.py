"""The paper's robustness experiments in simulation: every scenario, one table, one machine-readable line.

    python legged_gym/scripts/robustness.py --task=go2_sata --pretrained [--scenarios side_push,payload] [--trials 32]
    python legged_gym/scripts/robustness.py --all          # every shipped policy -> docs/robustness.md

Scenarios (legged_gym/evaluation/scenarios.py), in this order: single_leg_failure,
side_push, vertical_stomp, soft_terrain, tunnel, slippery, leg_sweep, payload,
ood_speed, latency (0-30 ms of actuation latency on the nominal robot), joint_dynamics
(the corners of the randomized joint model, Unitree's, at 0 and 15 ms). `--latency_ms 15`
runs every other scenario with every robot's actuation 15 ms late, `--latency_ms 0,15` at both (the
report's Table IV block shows them side by side).
`--set sim.solver_iterations=50 --set sim.ls_iterations=50` reruns them at a
converged solver setting (the default is the MJCF's 4 and 8). Robots start
standing on flat ground at deployment conditions and settle 2 s; success is no
fall, no ended episode and no diverged simulation during the phase. The last
line is `robustness: <scenario>=<success fraction> ...`.
"""

import sys
import time
from pathlib import Path

from legged_gym import LEGGED_GYM_ROOT_DIR
from legged_gym.deploy.spec import load_spec
from legged_gym.evaluation import figures
from legged_gym.evaluation.conditions import latency_overrides
from legged_gym.evaluation.policies import EnvSettings, PolicySource, add_policy_args, load
from legged_gym.evaluation.report import latency_key, write_report
from legged_gym.evaluation.robustness import run_scenario, solver_settings, summary_line, table
from legged_gym.evaluation.scenarios import SCENARIOS
from legged_gym.utils import cli
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.runs import LOG_ROOT, PRETRAINED_ROOT

REPORT = Path(LEGGED_GYM_ROOT_DIR) / "docs" / "robustness.md"
OWN_LATENCY = ("latency", "joint_dynamics")  # scenarios that set the latency themselves: run at 0 only


def parse_args(argv=None):
    p = cli.parser(__doc__.split("\n")[0])
    add_policy_args(p)
    p.add_argument("--log_root", default=str(LOG_ROOT))
    p.add_argument("--scenarios", default=",".join(SCENARIOS), help=f"comma-separated, of: {', '.join(SCENARIOS)}")
    p.add_argument("--trials", type=int, default=32, help="robots per scenario condition")
    p.add_argument("--all", action="store_true", help="every shipped policy; writes docs/robustness.md")
    p.add_argument("--report", default=str(REPORT), help="where --all writes its table")
    p.add_argument("--latency_ms", default="0",
                   help="every robot's actuation this many ms late in every scenario (the latency and joint_dynamics "
                        "scenarios run at 0 only: they set their own); multiples of the 5 ms substep, comma-separated "
                        "(0,15: each scenario at each, side by side in the report)")
    return p.parse_args(argv)


def selected(args) -> list[str]:
    names = [n.strip() for n in args.scenarios.split(",") if n.strip()]
    unknown = [n for n in names if n not in SCENARIOS]
    if unknown or not names:
        raise ConfigError(f"Unknown scenario(s) {', '.join(unknown) or '(none given)'}; choose from {', '.join(SCENARIOS)}.")
    if args.trials < 1:
        raise ConfigError(f"--trials must be at least 1, got {args.trials}.")
    return names


def latencies(args) -> list[float]:
    try:
        values = [float(v) for v in str(args.latency_ms).split(",") if v.strip()]
    except ValueError:
        raise ConfigError(f"--latency_ms takes comma-separated milliseconds, e.g. 0,15; got '{args.latency_ms}'.") from None
    for ms in values:
        latency_overrides(ms)  # a clear error for one that is not a whole number of substeps
    return values or [0.0]


def run_policy(args, source: PolicySource, names: list[str]) -> tuple[dict, str]:
    """Every scenario's results at every --latency_ms (keyed "<scenario>", or "<scenario>@15ms" for a latency
    other than 0), and the solver settings they ran at."""
    runs = [(name, ms) for ms in latencies(args) for name in names if ms == 0 or name not in OWN_LATENCY]
    results, solver = {}, ""
    for i, (name, ms) in enumerate(runs, 1):
        def make(num_envs, overrides, late=latency_overrides(ms)):  # a scenario's own latency comes after, and wins
            nonlocal solver
            env, policy = load(source, EnvSettings.from_args(args, num_envs=num_envs), [*late, *overrides])[:2]
            solver = solver_settings(env)
            return env, policy
        start, key = time.perf_counter(), latency_key(name, ms)
        results[key] = run_scenario(SCENARIOS[name](), make, args.trials, args.seed)
        rate = sum(r.success for r in results[key]) / len(results[key])
        print(f"[{i}/{len(runs)}] {key}: success {rate:.3f} ({time.perf_counter() - start:.0f} s)", flush=True)
    return results, solver


def main(argv=None) -> int:
    args = parse_args(argv)
    if args.seed is None:
        args.seed = 1
    start = time.perf_counter()
    try:
        names = selected(args)
        if not args.all:
            results, solver = run_policy(args, PolicySource.from_args(args), names)
            print(solver)
            print(table(results))
            print(summary_line(results))
            return 0
        per_policy = {}
        shipped = sorted(p for p in PRETRAINED_ROOT.glob("*") if (p / "deploy.json").is_file())
        if not shipped:
            raise ConfigError(f"No shipped policy in {PRETRAINED_ROOT}; run one with --policy or --load_run.")
        for folder in shipped:
            print(f"== {folder.name}", flush=True)
            per_policy[folder.name], solver = run_policy(args, PolicySource(folder.name, folder), names)
            print(summary_line(per_policy[folder.name]))
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    report = Path(args.report)
    trained_ms = {f.name: load_spec(f)["control"]["latency"]["trained_ms"] for f in shipped}
    write_report(report, per_policy, solver, "python legged_gym/scripts/robustness.py " + " ".join(argv or sys.argv[1:]),
                 time.perf_counter() - start, trained_ms)
    joint_names = load_spec(folder)["joint_names"]
    ran = set(next(iter(per_policy.values())))
    if "single_leg_failure" in ran:
        figures.single_leg_failure(per_policy, report.with_name("robustness_single_leg_failure.png"), joint_names)
    if "side_push" in ran:
        figures.push_success(per_policy, report.with_name("robustness_side_push.png"))
    print(f"Report: {report} (figures beside it)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
