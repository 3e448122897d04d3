"""Fit a Go2's joints and latency to its excitation log (excite_go2.py's), and write its robot profile.

    python legged_gym/scripts/identify_go2.py logs/runs/<time>_excite.mcap
    python legged_gym/scripts/identify_go2.py run.mcap --profile my_go2.json --figure my_go2.png

Fits, with mujoco.sysid on the export's Go2 hung (or --model's), per joint type (hip, thigh, calf): viscous damping,
friction loss, rotor armature and motor strength; and the loop's latency. Prints each value with its 95 %
interval and what the data could not identify, the residual on the log's held-out last seconds (default model,
then fitted), draws measured and fitted joints there, and writes the profile (JSON,
legged_gym/deploy/profile.py). docs/identification.md says what the numbers and the figure mean.
"""

import argparse
import sys
from pathlib import Path

from legged_gym.deploy.identify.fit import CHUNK_S, HOLDOUT_S, MAX_ITER, fit
from legged_gym.deploy.identify.model import FIT_DT
from legged_gym.deploy.identify.report import figure, profile_of, table
from legged_gym.deploy.identify.stand_log import read_stand_log
from legged_gym.deploy.encoders import EncoderNoise
from legged_gym.deploy.profile import write_profile
from legged_gym.utils.errors import ConfigError


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("log", type=Path, help="the excitation's run log (MCAP)")
    p.add_argument("--policy", help="the export the log was run with, if not where the log says")
    p.add_argument("--model", type=Path, help="the robot's MJCF whose links to fit on, with the export's joint "
                   "names (default: the export's scene.xml; e.g. Unitree's unitree_robots/go2/scene.xml)")
    p.add_argument("--profile", type=Path, help="where to write the profile (default: beside the log, .json)")
    p.add_argument("--figure", type=Path, help="the trajectory figure (default: beside the log, .png)")
    p.add_argument("--fit_dt", type=float, default=FIT_DT,
                   help="[s] the physics step of the fit's replays (a robot's log: the default; a simulator's: "
                        "its own step, to fit its numbers without its discretization)")
    p.add_argument("--holdout_s", type=float, default=HOLDOUT_S, help="the log's last seconds, never fitted")
    p.add_argument("--chunk_s", type=float, default=CHUNK_S, help="each replay's length from a measured state")
    d = EncoderNoise()
    p.add_argument("--q_noise", type=float, default=d.q_std, help="[rad] the encoders' position noise (std)")
    p.add_argument("--dq_noise", type=float, default=d.dq_std, help="[rad/s] their velocity noise (std)")
    p.add_argument("--max_iter", type=int, default=MAX_ITER)
    return p.parse_args(argv)


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        if min(args.holdout_s, args.chunk_s, args.q_noise, args.dq_noise, args.fit_dt) <= 0:
            raise ConfigError("--holdout_s, --chunk_s, --q_noise, --dq_noise and --fit_dt must be positive.")
        log = read_stand_log(args.log, args.policy)
        noise = EncoderNoise(q_std=args.q_noise, dq_std=args.dq_noise)
        print(f"{args.log}: {log.identity['excitation_s']:.1f} s of excitation on {log.export_dir}", flush=True)
        if args.model is not None and not args.model.is_file():
            raise ConfigError(f"no MJCF at {args.model}: give the robot's scene file, or leave --model out.")
        result = fit(log, noise, args.chunk_s, args.holdout_s, args.max_iter, model=args.model, dt=args.fit_dt)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print("\n".join(table(result)))
    profile = write_profile(args.profile or args.log.with_suffix(".json"), profile_of(result, log, noise))
    drawn = figure(result, log.spec["joint_names"], args.figure or args.log.with_suffix(".png"))
    print(f"profile: {profile}\nfigure: {drawn}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
