"""The paper's ablation study: SATA against SATA without the biomechanical model and without growth.

    python legged_gym/scripts/ablation.py                  # the shipped policies -> docs/ablation/report.md
    python legged_gym/scripts/ablation.py --policy go2_sata=logs/go2_sata/<run>/exported \
        --run go2_sata=logs/go2_sata/<run> ...             # any exports and runs, one label each

Per policy: the speed test at 1.5 and 1.8 m/s (reward summed over 10 s of walking,
tracking error, falls; the paper's Fig. 5b), the gait at 0.5, 1.0 and 1.5 m/s
(duty factors, diagonal synchrony, alternation, a contact timeline; Fig. 4), the
evaluation protocol's table and the robustness suite's success rates. Per run:
the training curves from its TensorBoard events on shared panels (Fig. 5a).
Policies default to the shipped exports of the ablation's three runs, all 1,000
iterations at seed 1 (go2_sata_1000, go2_sata_no_biomech, go2_sata_no_growth),
and the shipped go2_sata (2,100 iterations) for reference; runs default to their
`training/` folders. Everything runs at the fixed seed, so the report is the same
on a rerun on the same machine.
"""

import platform
import sys
import time
from pathlib import Path

from legged_gym import LEGGED_GYM_ROOT_DIR
from legged_gym.evaluation import ablation, figures
from legged_gym.evaluation.curves import has_events, plot, read_scalars
from legged_gym.evaluation.policies import EnvSettings, PolicySource, load_exported
from legged_gym.evaluation.protocol import COMMANDS, protocol_overrides, report, run_protocol
from legged_gym.evaluation.robustness import run_scenario
from legged_gym.evaluation.scenarios import SCENARIOS
from legged_gym.utils import cli
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.runs import PRETRAINED_ROOT

# label -> shipped export: the three runs of the ablation's budget (1,000 iterations, seed 1), and the shipped
# go2_sata trained 2,100 iterations, for reference
DEFAULT_POLICIES = {"go2_sata_1000": "go2_sata_1000", "go2_sata_no_biomech": "go2_sata_no_biomech",
                    "go2_sata_no_growth": "go2_sata_no_growth", "go2_sata_2100": "go2_sata"}
REPORT = Path(LEGGED_GYM_ROOT_DIR) / "docs" / "ablation" / "report.md"
CURVE_PANELS = [("Train/mean_reward", "mean episode reward"), ("Growth/G", "growth G(t)"),
                ("Metrics/standing_fraction", "fraction of robots standing (base > 0.2 m)"),
                ("Episode/rew_tracking_x", "tracking-x reward per second of episode")]


def parse_args(argv=None):
    p = cli.parser(__doc__.split("\n")[0])
    p.add_argument("--policy", action="append", default=[], metavar="LABEL=EXPORT_DIR",
                   help="an exported policy (with deploy.json); default: the shipped ablation policies")
    p.add_argument("--run", action="append", default=[], metavar="LABEL=RUN[,RESUMED_RUN...]",
                   help="training run folders for a policy's curves; default: its export's training/")
    p.add_argument("--robots", type=int, default=32, help="robots per speed in the speed test and gait")
    p.add_argument("--seconds", type=float, default=10.0, help="seconds of walking per speed")
    p.add_argument("--protocol_robots", type=int, default=64, help="robots per command in the protocol (0: skip it)")
    p.add_argument("--trials", type=int, default=32, help="robots per robustness condition (0: skip the suite)")
    p.add_argument("--report", default=str(REPORT), help="where the report goes (figures beside it)")
    p.set_defaults(seed=1)
    return p.parse_args(argv)


def policies(args) -> dict:
    """label -> export folder: the command line's, or the shipped ablation policies."""
    chosen = {k: Path(v) for k, v in cli.labelled(args.policy, "--policy").items()}
    if not chosen:
        chosen = {label: PRETRAINED_ROOT / folder for label, folder in DEFAULT_POLICIES.items()}
    missing = [f"{label} ({path})" for label, path in chosen.items() if not (path / "deploy.json").is_file()]
    if missing:
        raise ConfigError(f"No exported policy for {', '.join(missing)}: train and export it (train.py, then "
                          "play.py), or pass --policy LABEL=<exported dir>.")
    return chosen


def runs(args, chosen: dict) -> dict:
    """label -> run folders with TensorBoard events: the command line's, else the policy's training/."""
    given = {k: [Path(f) for f in v.split(",")] for k, v in cli.labelled(args.run, "--run").items()}
    for label, path in chosen.items():
        if label not in given and has_events(path / "training"):
            given[label] = [path / "training"]
    empty = [str(f) for folders in given.values() for f in folders if not has_events(f)]
    if empty:
        raise ConfigError(f"No TensorBoard events in {', '.join(empty)}; pass run folders under logs/<experiment>/.")
    return given


def measure(args, label: str, export: Path) -> dict:
    """Speed test, gait, protocol and robustness of one exported policy."""
    def make(num_envs, overrides):
        return load_exported(PolicySource(export=export), EnvSettings.from_args(args, num_envs=num_envs), overrides)

    start, speeds = time.perf_counter(), ablation.speeds()
    env, policy = make(args.robots * len(speeds), ablation.STANDING)
    record = ablation.walk(env, policy, speeds, args.robots, args.seconds)
    out = {"walk": ablation.per_speed(record, speeds, args.robots), "dt": env.step_dt}
    print(f"{label}: speed test and gait ({time.perf_counter() - start:.0f} s)", flush=True)
    if args.protocol_robots > 0:
        out["protocol"] = run_protocol(
            lambda terrain: make(args.protocol_robots * len(COMMANDS), protocol_overrides(terrain)),
            args.protocol_robots, 10.0)
    if args.trials > 0:
        out["robustness"] = {name: run_scenario(SCENARIOS[name](), make, args.trials, args.seed) for name in SCENARIOS}
    out["seconds"] = time.perf_counter() - start
    print(f"{label}: done in {out['seconds']:.0f} s", flush=True)
    return out


STAND_HOLD = 20  # iterations a standing fraction must hold: a random policy at full torque throws bases up


def curve_milestones(curves: dict) -> list[str]:
    """When each run stood (standing fraction 0.25, 0.5 held for STAND_HOLD iterations) and its reward at a
    few iterations."""
    lines = ["| run | iterations | standing 0.25 from | standing 0.5 from | reward at 250 / 500 / 750 / 1000 "
             "| last reward |", "|---|---|---|---|---|---|"]
    for label, c in curves.items():
        its, stand = c.get("Metrics/standing_fraction", ([], []))
        r_its, reward = c.get("Train/mean_reward", ([], []))

        def first(level):
            held = (k for k in range(len(stand) - STAND_HOLD + 1) if min(stand[k:k + STAND_HOLD]) >= level)
            return next((str(its[k]) for k in held), "never")

        at = [f"{reward[r_its.index(i)]:.1f}" if i in r_its else "-" for i in (250, 500, 750, 1000)]
        lines.append(f"| {label} | {r_its[-1] + 1 if r_its else 0} | {first(0.25)} | {first(0.5)} | {' / '.join(at)} | "
                     f"{reward[-1] if reward else float('nan'):.1f} |")
    return lines


def walk_tables(results: dict) -> list[str]:
    lines = ["| policy | speed [m/s] | reward over the walk (mean +- sd) | mean \\|vx - cmd\\| [m/s] "
             "| mean vx [m/s] | fell |", "|---|---|---|---|---|---|"]
    for label, r in results.items():
        for row in (w for w in r["walk"] if w["speed"] in ablation.SPEED_TEST):
            lines.append(f"| {label} | {row['speed']:g} | {row['reward']:.1f} +- {row['reward_std']:.1f} | "
                         f"{row['vx_err']:.3f} | {row['vx']:.3f} | {row['fall']:.2f} |")
    lines += ["", *term_table(results)]
    lines += ["", "| policy | speed [m/s] | duty FL / FR / RL / RR | diagonal sync FL+RR / FR+RL | alternation | "
              "duty spread | 3-leg support | steps/s | coherent | fell |", "|---|---|---|---|---|---|---|---|---|---|"]
    for label, r in results.items():
        for row in (w for w in r["walk"] if w["speed"] in ablation.GAIT_SPEEDS):
            g = row["gait"]
            cells = "- | - | - | - | - | -" if g is None else (
                f"{' / '.join(f'{d:.2f}' for d in g['duty'])} | "
                f"{' / '.join(f'{s:.2f}' for s in g['diagonal_sync'])} | "
                f"{g['alternation']:.2f} | {g['duty_spread']:.2f} | {g['three_leg']:.2f} | {g['steps_per_s']:.1f}")
            lines.append(f"| {label} | {row['speed']:g} | {cells} | {row['coherent']:.2f} | {row['fall']:.2f} |")
    return lines


def term_table(results: dict) -> list[str]:
    """The speed test's reward split by term (weighted, summed over the walk): what makes one total higher."""
    names = list(dict.fromkeys(n for r in results.values() for w in r["walk"] for n in w["terms"]))
    lines = ["| policy | speed [m/s] | " + " | ".join(names) + " |", "|---|---" + "|---" * len(names) + "|"]
    for label, r in results.items():
        for row in (w for w in r["walk"] if w["speed"] in ablation.SPEED_TEST):
            cells = [f"{row['terms'][n]:.1f}" if n in row["terms"] else "-" for n in names]
            lines.append(f"| {label} | {row['speed']:g} | " + " | ".join(cells) + " |")
    return lines


def robustness_table(results: dict) -> list[str]:
    names = list(SCENARIOS)
    lines = ["| policy | " + " | ".join(names) + " |", "|---" * (len(names) + 1) + "|"]
    for label, r in results.items():
        cells = [f"{sum(c.success for c in r['robustness'][n]) / len(r['robustness'][n]):.2f}" for n in names]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return lines


def write_report(path: Path, results: dict, curves: dict, command: str, seconds: float, walk_s: float) -> None:
    lines = ["# Ablation study (generated by `ablation.py`)", "",
             f"Command: `{command}`; run time {seconds / 60:.1f} min on a {platform.machine()} CPU machine "
             f"({cpu_model()}). Speed test and gait: robots start standing on flat ground at full capacity "
             f"(G = 1), settle 2 s, then walk straight at the speed for {walk_s:g} s; rewards are each task's own "
             "reward summed over the walk. Gait figures after the first second of walking, over robots that "
             "did not fall.", ""]
    if curves:
        lines += ["## Training curves (the paper's Fig. 5a)", "", "![training curves](ablation_curves.png)", "",
                  *curve_milestones(curves), "", f"A standing fraction counts from the first iteration it holds "
                  f"for {STAND_HOLD} iterations.", ""]
    lines += ["## Speed test (Fig. 5b) and gait (Fig. 4)", "", "![speed test](ablation_speed_test.png)", "",
              *walk_tables(results), "", "![foot contacts](ablation_gait.png)", ""]
    if all("robustness" in r for r in results.values()):
        lines += ["## Robustness suite (success rates; `robustness.py`)", "", *robustness_table(results), ""]
    for label, r in results.items():
        if "protocol" in r:
            lines += [f"## Evaluation protocol: {label}", "", "```", report(r["protocol"]), "```", ""]
    path.write_text("\n".join(lines))


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def main(argv=None) -> int:
    args, start = parse_args(argv), time.perf_counter()
    try:
        chosen = policies(args)
        run_folders = runs(args, chosen)
        results = {label: measure(args, label, export) for label, export in chosen.items()}
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    out = Path(args.report)
    out.parent.mkdir(parents=True, exist_ok=True)
    curves = {label: read_scalars(folders, [t for t, _ in CURVE_PANELS]) for label, folders in run_folders.items()}
    if curves:
        plot(curves, out.with_name("ablation_curves.png"), "training curves", CURVE_PANELS)
    rows = {label: r["walk"] for label, r in results.items()}
    figures.speed_test(rows, out.with_name("ablation_speed_test.png"), ablation.SPEED_TEST)
    dt = next(iter(results.values()))["dt"]
    figures.gait_timelines(rows, out.with_name("ablation_gait.png"), ablation.GAIT_SPEEDS, dt)
    write_report(out, results, curves, "python legged_gym/scripts/ablation.py " + " ".join(argv or sys.argv[1:]),
                 time.perf_counter() - start, args.seconds)
    print("\n".join(walk_tables(results)))
    print(f"Report: {out} (figures beside it)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
