"""Excite a Go2 hung on a stand, joint by joint, and log it for identify_go2.py.

    python legged_gym/scripts/excite_go2.py --pretrained --net eth0 --release_sport_mode
    python legged_gym/scripts/excite_go2.py --pretrained --net eth0 --seconds 60 --log my_go2.mcap

BEFORE: hang the robot on a stand by its body, every foot free of the ground and of the stand, nothing and
nobody within reach of the legs (they swing up to 0.5 rad about the standing pose); hold the remote (L2 + B
latches damping mode). The command refuses to start while the lowstate's foot forces say a foot carries
weight, and asks you to confirm the rest unless --yes.

Sends, over the same DDS link, safety layer and run log as deploy_go2.py, per joint a multisine torque
(0.25-8 Hz) around a soft hold of the standing pose, for --seconds (at most 60), with a progress bar. Bounded:
torque under 10 N m, every joint inside its trained range less 0.15 rad and under 15 rad/s, or damping mode;
and the safety layer's triggers (legged_gym/deploy/safety.py). Then: identify_go2.py <the log>.
"""

import argparse
import json
import signal
import sys
import threading
import time
from pathlib import Path

from legged_gym.deploy.identify.excitation import MAX_SECONDS, Excitation, ExcitationCfg
from legged_gym.deploy.identify.stand import excite
from legged_gym.deploy.robot_loop import REALTIME_SWITCH_S
from legged_gym.deploy.run_log import RunLogWriter, run_metadata
from legged_gym.deploy.safety import SafetyCfg, SafetyLayer
from legged_gym.deploy.spec import load_spec
from legged_gym.deploy.unitree import Go2Link, import_sdk, release_sport_mode
from legged_gym.utils import cli
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.runs import LOG_ROOT

CHECKLIST = ("the robot hangs on its stand by the body, every foot free; nothing and nobody within reach of "
             "the legs; the remote in hand (L2+B: damping)")


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    cli.add_export_source(p, "an exported policy folder (its deploy.json and scene.xml)")
    p.add_argument("--net", required=True, help="network interface to the robot (lo: a stand-in)")
    p.add_argument("--domain", type=int, default=0, help="DDS domain id (default 0, the robot's)")
    p.add_argument("--seconds", type=float, default=MAX_SECONDS, help=f"how long (at most {MAX_SECONDS:g})")
    p.add_argument("--seed", type=int, default=0, help="the multisines' phases")
    p.add_argument("--max_foot_force", type=float, default=ExcitationCfg().max_foot_force,
                   help="a foot reading more (the lowstate's foot_force units) carries weight: refuse / damp")
    p.add_argument("--log", type=Path, help=f"the run log (default {LOG_ROOT / 'runs'}/<time>_excite.mcap)")
    p.add_argument("--lockstep", action="store_true", help="pace by a stand-in's lowstate (--net lo)")
    p.add_argument("--release_sport_mode", action="store_true", help="switch off Unitree's sport-mode service")
    p.add_argument("--yes", action="store_true", help="skip the confirmation of the checklist")
    args = p.parse_args(argv)
    if not 0 < args.seconds <= MAX_SECONDS:
        p.error(f"--seconds must be in (0, {MAX_SECONDS:g}]")
    return args


def confirmed(args) -> bool:
    print(f"before the excitation: {CHECKLIST}.", flush=True)
    return args.yes or input("all of it true? [y/N] ").strip().lower() == "y"


def main(argv=None) -> int:
    args = parse_args(argv)
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    sys.setswitchinterval(REALTIME_SWITCH_S)
    if not confirmed(args):
        print("not started.")
        return 1
    log = None
    try:
        export_dir = cli.export_dir(args)
        spec = load_spec(export_dir)
        cfg = ExcitationCfg(seconds=args.seconds, seed=args.seed, max_foot_force=args.max_foot_force)
        excitation, safety = Excitation(cfg, spec), SafetyLayer(SafetyCfg(), spec)
        sdk = import_sdk()
        link = Go2Link(sdk, spec["joint_names"], args.net, args.domain)
        if args.release_sport_mode:
            release_sport_mode(sdk)
        path = args.log or LOG_ROOT / "runs" / f"{time.strftime('%Y-%m-%d_%H-%M-%S')}_excite.mcap"
        log = RunLogWriter(path, run_metadata(export_dir, spec) | {"excitation": json.dumps(cfg.to_dict())})
        result = excite(link, safety, excitation, log, stop, spec["control"]["sim_dt"], args.lockstep)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    finally:
        if log is not None:
            log.close()
    print(result.report(), flush=True)
    print(f"run log: {log.path} ({log.ticks} ticks); next: identify_go2.py {log.path}", flush=True)
    return 3 if result.reason not in (None, "Ctrl-C") and not result.reason.startswith("remote") else 0


if __name__ == "__main__":
    sys.exit(main())
