"""The paper's ablation study: SATA against SATA without the biomechanical model and without growth.

    python legged_gym/scripts/ablation.py                  # the shipped policies -> logs/ablation/report.md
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

import sys
import time
from pathlib import Path

from legged_gym.evaluation import ablation, figures
from legged_gym.evaluation.curves import has_events, plot, read_scalars
from legged_gym.evaluation.policies import EnvSettings, PolicySource, load_exported
from legged_gym.evaluation.protocol import protocol_overrides, run_protocol
from legged_gym.evaluation.robustness import run_scenario
from legged_gym.evaluation.ablation_report import CURVE_PANELS, walk_tables, write_report
from legged_gym.evaluation.scenarios import PAPER_SCENARIOS, SCENARIOS
from legged_gym.utils import cli
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.runs import LOG_ROOT, PRETRAINED_ROOT

# label -> shipped export: the three runs of the ablation's budget (1,000 iterations, seed 1), and the shipped
# go2_sata trained 2,100 iterations, for reference
DEFAULT_POLICIES = {"go2_sata_1000": "go2_sata_1000", "go2_sata_no_biomech": "go2_sata_no_biomech",
                    "go2_sata_no_growth": "go2_sata_no_growth", "go2_sata_2100": "go2_sata"}
REPORT = LOG_ROOT / "ablation" / "report.md"  # unless --out names a file



def parse_args(argv=None):
    p = cli.parser(__doc__.split("\n")[0])
    p.add_argument("--policy", action="append", default=[], metavar="LABEL=EXPORT_DIR",
                   help="an exported policy (with deploy.json); default: the shipped ablation policies")
    p.add_argument("--run", action="append", default=[], metavar="LABEL=RUN[,RESUMED_RUN...]",
                   help="training run folders for a policy's curves; default: its export's training/")
    p.add_argument("--robots", type=int, default=32, help="robots per speed in the speed test and gait")
    p.add_argument("--seconds", type=float, default=10.0, help="seconds of walking per speed")
    p.add_argument("--protocol_robots", type=int, default=64,
                   help="the protocol's block of robots, 1 to 6 a command (64; 0: skip it)")
    p.add_argument("--trials", type=int, default=32, help="robots per robustness condition (0: skip the suite)")
    p.add_argument("--out", default=str(REPORT), help="where the report goes, figures beside it (default: %(default)s)")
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
            lambda terrain, num_envs: make(num_envs, protocol_overrides(terrain)),
            args.protocol_robots, 10.0)
    if args.trials > 0:
        out["robustness"] = {name: run_scenario(SCENARIOS[name](), make, args.trials, args.seed)
                             for name in PAPER_SCENARIOS}
    out["seconds"] = time.perf_counter() - start
    print(f"{label}: done in {out['seconds']:.0f} s", flush=True)
    return out


def main(argv=None) -> int:
    args, start = parse_args(argv), time.perf_counter()
    try:
        chosen = policies(args)
        run_folders = runs(args, chosen)
        results = {label: measure(args, label, export) for label, export in chosen.items()}
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    out = Path(args.out)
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
