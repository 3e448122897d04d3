"""The paper's robustness experiments in simulation: every scenario, one table, one machine-readable line.

    python legged_gym/scripts/robustness.py --task=go2_sata --pretrained [--scenarios side_push,payload] [--trials 32]
    python legged_gym/scripts/robustness.py --all     # every shipped policy -> logs/robustness/robustness.md

Scenarios (legged_gym/evaluation/scenarios.py), in this order: single_leg_failure,
side_push, vertical_stomp, soft_terrain, tunnel, slippery, leg_sweep, payload,
ood_speed, latency (0-30 ms of actuation latency on the nominal robot), joint_dynamics
(the corners of the randomized joint model, Unitree's, at 0 and 15 ms). `--latency_ms 15`
runs every other scenario with every robot's actuation 15 ms late, `--latency_ms 0,15` at both (the
report's Table IV block shows them side by side). `--profile <file>` runs them on the Go2 a robot profile
describes (identify_go2.py): its fitted joints, at its latency to the nearest 5 ms substep.
`--set sim.solver_iterations=50 --set sim.ls_iterations=50` reruns them at a
converged solver setting (the default is the MJCF's 4 and 8). Robots start
standing on flat ground at deployment conditions and settle 2 s; success is no
fall, no ended episode and no diverged simulation during the phase. The last
line is `robustness: <scenario>=<success fraction> ...`.
"""

import sys
from functools import partial

from legged_gym.evaluation.conditions import profile_overrides
from legged_gym.evaluation.policies import EnvSettings, PolicySource, add_policy_args
from legged_gym.evaluation.robustness import REPORT, latencies, run_all, run_suite, selected, summary_line, table
from legged_gym.evaluation.scenarios import SCENARIOS
from legged_gym.utils import cli
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.runs import LOG_ROOT


def parse_args(argv=None):
    p = cli.parser(__doc__.split("\n")[0])
    add_policy_args(p)
    p.add_argument("--log_root", default=str(LOG_ROOT))
    p.add_argument("--scenarios", default=",".join(SCENARIOS), help=f"comma-separated, of: {', '.join(SCENARIOS)}")
    p.add_argument("--trials", type=int, default=32, help="robots per scenario condition")
    p.add_argument("--all", action="store_true", help="every shipped policy in resources/policies/; writes a report")
    p.add_argument("--out", default=str(REPORT), help="where --all writes its report, figures beside it "
                                                      "(default: %(default)s)")
    p.add_argument("--latency_ms", default="0",
                   help="every robot's actuation this many ms late in every scenario (the latency and joint_dynamics "
                        "scenarios run at 0 only: they set their own); multiples of the 5 ms substep, comma-separated "
                        "(0,15: each scenario at each, side by side in the report)")
    p.add_argument("--profile", help="a robot profile (identify_go2.py): every scenario on that Go2, its joints and "
                                     "latency (instead of --latency_ms)")
    return p.parse_args(argv)


def main(argv=None) -> int:
    args = parse_args(argv)
    args.seed = 1 if args.seed is None else args.seed
    settings = lambda num_envs: EnvSettings.from_args(args, num_envs=num_envs)  # noqa: E731
    log = partial(print, flush=True)
    try:
        names, latency_ms = selected(args.scenarios, args.trials), latencies(args.latency_ms)
        robot = []
        if args.profile:
            if args.all or latency_ms != [0.0]:
                raise ConfigError("--profile brings its robot's latency and is for one policy: give it without "
                                  "--latency_ms and --all.")
            robot, ms = profile_overrides(args.profile)
            latency_ms = [ms]
            print(f"the Go2 of {args.profile}: its joints, latency {ms:g} ms", flush=True)
        if args.all:
            command = "python legged_gym/scripts/robustness.py " + " ".join(sys.argv[1:] if argv is None else argv)
            out = run_all(settings, names, latency_ms, args.trials, args.seed, args.out, command, log)
            print(f"Report: {out} (figures beside it)")
            return 0
        results, solver = run_suite(PolicySource.from_args(args), settings, names, latency_ms, args.trials,
                                    args.seed, log, robot)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(solver)
    print(table(results))
    print(summary_line(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
