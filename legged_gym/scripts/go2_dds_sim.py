"""A stand-in Go2 on the loopback interface: the Go2 in MuJoCo behind rt/lowstate and rt/lowcmd.

    python legged_gym/scripts/go2_dds_sim.py --pretrained --keyboard &          # steer from this terminal
    python legged_gym/scripts/deploy_go2.py --pretrained --net lo
    python legged_gym/scripts/go2_dds_sim.py --pretrained go2_sata --seconds 12 --command 1,0,0 &
    python legged_gym/scripts/deploy_go2.py --pretrained go2_sata --net lo --seconds 10 --command 1,0,0

Simulates the Go2 as it is built (`--world robot`: its mechanical joint ranges,
Unitree's joint damping and friction loss and feet), that robot hung on a stand
(`--world hung`, for excite_go2.py), or the export's own scene (`--world
training`, deploy_mujoco's). Runs in real time until --seconds pass
or Ctrl-C, then prints what the robot did in play.py's table (`--command` is
only the reference for its tracking rows). The remote in its lowstate is the
keyboard (`--keyboard`: w/s a/d q/e move the sticks, space releases them, g
starts the policy, b damps, x ends the run) or a script (`--remote
"0:L2+A; 2:ly=1; 8:"`, times after the first lowcmd). `--fault stale|tilt|joint
--fault_at S` exercises deploy_go2's safety layer (legged_gym/deploy/dds_sim.py
says what each does).

`--lockstep` (with deploy_go2.py --lockstep) steps the physics once per lowcmd,
each answering the state published before it, and counts simulated seconds: the
same messages and safety layer, deterministic where a loaded CPU cannot keep
200 Hz and late ticks would add latency the policy was not trained with.
`--latency_ms` applies each lowcmd that long after it arrived (in lockstep, that
many physics steps), its kp and kd terms on the joint state of that moment, as a
motor driver does: a robot's actuation latency, deterministically. `--profile
<file>` simulates the Go2 a robot profile describes (identify_go2.py writes one):
its joints' damping, friction loss, armature and motor strength, and, unless
--latency_ms says otherwise, its latency. `--encoder_noise` reads q and dq as a
Go2's encoders are assumed to (legged_gym/deploy/encoders.py).
"""

import argparse
import select
import signal
import sys
import threading
import time
from pathlib import Path

from legged_gym.deploy.dds_sim import FAULTS, DDSStandIn
from legged_gym.deploy.encoders import EncoderNoise
from legged_gym.deploy.profile import latency_ms, load_profile
from legged_gym.deploy.remote import KEYBOARD_HELP, Keyboard
from legged_gym.deploy.robot_loop import REALTIME_SWITCH_S
from legged_gym.deploy.sim2sim import WORLDS
from legged_gym.deploy.unitree import import_sdk
from legged_gym.utils import cli
from legged_gym.utils.cli import parse_command
from legged_gym.utils.errors import ConfigError


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    cli.add_export_source(p, "an exported policy folder: its scene.xml and start keyframe")
    p.add_argument("--domain", type=int, default=0, help="DDS domain id (default 0)")
    p.add_argument("--seconds", type=float, default=60.0, help="how long to run (simulated seconds in lockstep)")
    p.add_argument("--command", type=parse_command, default=[0.0, 0.0, 0.0],
                   help="the command deploy_go2 was given, for the tracking rows of the summary")
    p.add_argument("--start", choices=("lying", "keyframe"), default="lying",
                   help="lying flat (as on a real robot), or the scene's start keyframe (deploy_mujoco's start)")
    p.add_argument("--settle_s", type=float, default=0.0,
                   help="lie limp this long before the channels open (a robot laid down and left); default: "
                        "held in the start pose until the first lowcmd, as training starts an episode")
    p.add_argument("--fault", choices=FAULTS)
    p.add_argument("--fault_at", type=float, default=2.0, help="[s] after the first lowcmd, when the fault starts")
    p.add_argument("--lockstep", action="store_true",
                   help="one physics step per lowcmd, on simulated time (with deploy_go2.py --lockstep)")
    p.add_argument("--latency_ms", type=float, default=None,
                   help="apply each lowcmd this long after it arrives (lockstep: whole physics steps, rounded up); "
                        "default 0, or the profile's")
    p.add_argument("--profile", type=Path, help="a robot profile (identify_go2.py): simulate that Go2")
    p.add_argument("--encoder_noise", action="store_true", help="q and dq with a Go2's encoder noise")
    p.add_argument("--world", choices=WORLDS, default="robot",
                   help="the Go2 as it is built (default), or the export's training scene")
    remote = p.add_mutually_exclusive_group()
    remote.add_argument("--remote", default="", help='a scripted remote, "T:HELD; ...", e.g. "0:L2+A; 2:ly=1; 8:"')
    remote.add_argument("--keyboard", action="store_true", help="this terminal's keys as the remote")
    args = p.parse_args(argv)
    if args.latency_ms is not None and args.latency_ms < 0:
        p.error("--latency_ms is a delay: give 0 or more")
    sys.setswitchinterval(REALTIME_SWITCH_S)
    try:
        export_dir = cli.export_dir(args)
        profile = load_profile(args.profile) if args.profile else None
        latency = args.latency_ms if args.latency_ms is not None else (latency_ms(profile) if profile else 0.0)
        keyboard = Keyboard() if args.keyboard else None
        sim = DDSStandIn(import_sdk(), export_dir, args.command, args.domain, args.fault, args.fault_at,
                         lying=args.start == "lying", settle_s=args.settle_s, lockstep=args.lockstep,
                         world=args.world, remote_script=args.remote, keyboard=keyboard,
                         latency_ms=latency, profile=profile,
                         encoder_noise=EncoderNoise() if args.encoder_noise else None)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: sim.stop.set())
    print(f"go2_dds_sim: {export_dir} on lo, domain {args.domain}, {args.world} world"
          f"{', lockstep' if args.lockstep else ''}, lowcmd applied {latency:g} ms late"
          f"{f', the robot of {args.profile}' if profile else ''}"
          f"{', encoder noise' if args.encoder_noise else ''}", flush=True)
    if keyboard is not None:
        print(KEYBOARD_HELP, flush=True)
        threading.Thread(target=read_keys, args=(keyboard, sim.stop), daemon=True).start()
    summary = sim.run(args.seconds)
    print(summary.table(internals=False) if summary.cmd else "no lowcmd in torque mode: nothing to summarize")
    print(f"lowcmd: {sim.received} received ({sim.damping} in damping mode), {sim.dropped} dropped for a bad CRC; "
          f"lowstate: {sim.published} published, longest gap {sim.max_gap_s * 1e3:.1f} ms", flush=True)
    print(f"base height at the end of torque mode: {sim.torque_mode_height:.3f} m", flush=True)
    print(sim.track.lines(), flush=True)
    return 0


def read_keys(keyboard: Keyboard, stop: threading.Event) -> None:
    """This terminal's key presses into `keyboard`, one character at a time, until `stop`."""
    import termios
    import tty
    fd = sys.stdin.fileno()
    saved = termios.tcgetattr(fd)
    try:
        tty.setcbreak(fd)
        while not stop.is_set():
            if select.select([sys.stdin], [], [], 0.1)[0]:
                keyboard.press(sys.stdin.read(1), time.monotonic())
    finally:
        termios.tcsetattr(fd, termios.TCSADRAIN, saved)


if __name__ == "__main__":
    sys.exit(main())
