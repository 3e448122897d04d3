"""Evaluation protocol: full capacity, estimated velocity, robots starting lying flat, a fixed rough ground.

    python legged_gym/scripts/evaluate.py --task=go2_sata [--load_run RUN | --policy <exported dir> | --pretrained]

On flat ground and on the protocol's rough ground (the task's terrain in the
graded layout: every slope up and down, a fifth of the tiles smooth, the same
for every seed), commands one non-zero component at a time for 10 s: vx in {0,
0.5, 1, 1.5} m/s, vy in {-0.3, 0.3} m/s, yaw in {-1, 1} rad/s, all at once, each
command's robots on every one of the 64 tiles in turn; the fast commands get more
robots (1 to 6 blocks of --robots, 64: 1,728 robots in all). Per command and
terrain: mean tracking error of the commanded component over the last 8 s and
its 95 % interval (`+-`), fall rate (flipped, or base below 0.12 m for 1 s after
standing), time to stand up (base above 0.2 m; 10 s if never), mean |torque|, and
the share of robots whose episode the joint-limit termination ended (`limit
ends`). Then the five figures' 95 % half-widths over robots (`ci95:`) and the
machine-readable last line (`eval:`); vx_err averages the four vx commands.
The seed (default 1) draws only the robots: their randomization and where on
their tile they start. `--seeds 1,2,3` runs the protocol once per seed, prints
each seed's last line, the range of each figure over them, and the table and
last line over all their robots.
`--true_velocity` (checkpoints only) feeds the actor the simulator's velocity
instead of its estimate: a diagnosis of actor against estimator, not the protocol.
`--latency_ms X` runs the protocol with every robot's torque (or PD target)
reaching the motors X ms after the state it was computed from (a multiple of
the 5 ms substep; default 0, as in training without latency); `--nominal` on the
export's nominal robot (no added mass, friction 1, no pushes) instead of the
randomized ones; `--profile <file>` on the Go2 a robot profile describes
(identify_go2.py): every robot with its fitted joints and latency (to the
nearest 5 ms substep), with --nominal also its nominal masses and friction.
The last line keeps its format under each. `--record` (checkpoints
only) appends the five figures to the run's evaluations.csv, which plot_curves.py
draws over iterations (`Eval/rough_vx_err`, ...). See docs/evaluation.md.
"""

import sys
from pathlib import Path

from legged_gym.evaluation import records
from legged_gym.evaluation.conditions import NOMINAL, latency_overrides, profile_overrides
from legged_gym.evaluation.policies import EnvSettings, PolicySource, add_policy_args, load
from legged_gym.evaluation.protocol import (eval_line, pooled_over_seeds, protocol_overrides, report,
                                            run_protocol, seed_spread, summary)
from legged_gym.utils.machine import cpu_model
from legged_gym.utils.runs import LOG_ROOT, checkpoints
from legged_gym.utils import cli
from legged_gym.utils.errors import ConfigError


def make(args, source: PolicySource, terrain: str, num_envs: int, loaded: list, seed: int):
    settings = EnvSettings.from_args(args, num_envs=num_envs, seed=seed)
    robot = profile_overrides(args.profile)[0] if args.profile else latency_overrides(args.latency_ms)
    overrides = protocol_overrides(terrain) + (NOMINAL if args.nominal else []) + robot
    env, policy, path = load(source, settings, overrides, "simulator" if args.true_velocity else "estimate")
    loaded.append(Path(path))
    return env, policy


def record(args, checkpoint: Path, results: dict) -> Path:
    """One row of the checkpoint's run's evaluations.csv (`records`)."""
    iteration = {path: i for i, path in checkpoints(checkpoint.parent).items()}[checkpoint]
    robots = f"profile {args.profile}" if args.profile else "nominal" if args.nominal else "randomized"
    conditions = {"latency_ms": args.latency_ms, "robots": robots,
                  "velocity": "simulator" if args.true_velocity else "estimate", "cpu": cpu_model()}
    return records.append(checkpoint.parent, iteration, summary(results), conditions)


def main(argv=None) -> int:
    p = cli.parser(__doc__.split("\n")[0])
    add_policy_args(p)
    p.add_argument("--log_root", default=str(LOG_ROOT))
    p.add_argument("--robots", type=int, default=64, help="robots in a block: each command runs 1 to 6 blocks (protocol: 64, one a tile)")
    p.add_argument("--seconds", type=float, default=10.0, help="seconds per command (protocol: 10)")
    p.add_argument("--true_velocity", action="store_true",
                   help="the actor sees the simulator's velocity, not its estimate (diagnosis, checkpoints only)")
    p.add_argument("--latency_ms", type=float, default=0.0,
                   help="every robot's actuation latency [ms], a multiple of 5 (default 0)")
    p.add_argument("--nominal", action="store_true", help="the export's nominal robot instead of randomized ones")
    p.add_argument("--profile", type=Path,
                   help="a robot profile (identify_go2.py): every robot with that Go2's joints and latency")
    p.add_argument("--record", action="store_true",
                   help="append the figures to the run's evaluations.csv (learning curves draw them: plot_curves.py)")
    p.add_argument("--seeds", help="comma-separated seeds: the protocol once per seed, figures averaged over them")
    args = p.parse_args(argv)
    seeds = parse_seeds(p, args)
    try:
        source, loaded = PolicySource.from_args(args), []
        if args.profile:
            if args.latency_ms:
                raise ConfigError("--profile brings its robot's latency: give --profile or --latency_ms, not both.")
            args.latency_ms = profile_overrides(args.profile)[1]
        if args.record and source.export is not None:
            raise ConfigError("--record writes a row of a training run's evaluations: use --load_run/--checkpoint, "
                              "not --policy or --pretrained.")
        runs = []
        for seed in seeds:
            runs.append(run_protocol(lambda terrain, n: make(args, source, terrain, n, loaded, seed), args.robots,
                                     args.seconds))
            if len(seeds) > 1:
                print(f"seed {seed}: {eval_line(runs[-1])}", flush=True)
        results = pooled_over_seeds(runs)
        if args.record:
            print(f"Recorded in {record(args, loaded[0], results)}")
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    if args.true_velocity:
        print("actor on the simulator's velocity (a diagnosis, not the protocol)")
    if args.latency_ms or args.nominal or args.profile:
        robots = "nominal robot" if args.nominal else "randomized robots"
        joints = f", the joints of {args.profile}" if args.profile else ""
        print(f"conditions: latency {args.latency_ms:g} ms, {robots}{joints}")
    if len(seeds) > 1:
        print(seed_spread(seeds, runs))
        print(f"mean over {len(seeds)} seeds:")
    print(report(results))
    return 0


def parse_seeds(p, args) -> list:
    """The seeds to run: `--seeds`, else `--seed`, else the protocol's 1."""
    if args.seeds is None:
        return [1 if args.seed is None else args.seed]
    if args.seed is not None:
        p.error("give --seed or --seeds, not both")
    try:
        seeds = [int(s) for s in args.seeds.split(",")]
    except ValueError:
        p.error(f"--seeds takes whole numbers separated by commas (e.g. 1,2,3), got '{args.seeds}'")
    if len(set(seeds)) != len(seeds):
        p.error(f"--seeds repeats a seed: '{args.seeds}'")
    if args.record and len(seeds) > 1:
        p.error("--record writes one evaluation per row: give one seed")
    return seeds


if __name__ == "__main__":
    sys.exit(main())
