"""Roll out a trained policy at full capacity; video, torque plot, viewer; export it for deployment.

    python legged_gym/scripts/play.py --task=go2_sata [--load_run RUN] [--checkpoint N | --policy DIR | --pretrained]
        [--num_envs 16] [--seconds 10] [--command 1.0,0,0] [--nominal] [--video out.mp4] [--plot out.png]
        [--gait gait.png] [--viewer]

Deployment conditions: G = 1 (tau_end, f_end, full-capacity rewards), the
actor sees the estimated velocity, no pushes, no action/observation loss, no
observation noise; `--nominal` also drops the robot's randomization (masses,
friction, initial joints and fatigue), as deploy_mujoco.py runs it. The policy
is exported to <run>/exported/ (see legged_gym/deploy/export.py) and a summary
table is printed. `--policy` plays an exported folder instead of a checkpoint,
`--pretrained` the one shipped in resources/policies/<task>/.
"""

import os
import sys
from pathlib import Path

if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
    os.environ.setdefault("MUJOCO_GL", "egl")  # offscreen video; read when mujoco is first imported

from legged_gym.deploy.export import export_policy
from legged_gym.evaluation.conditions import NOMINAL
from legged_gym.evaluation.playback import play, report_gait
from legged_gym.evaluation.policies import add_policy_args, from_command_line, load
from legged_gym.evaluation.render import FPS, VideoRecorder, Viewer, plot_leg
from legged_gym.metrics.summary import Summary
from legged_gym.utils import cli
from legged_gym.utils.cli import parse_command
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.runs import LOG_ROOT

def parse_args(argv=None):
    p = cli.parser(__doc__.split("\n")[0])
    p.add_argument("--seconds", type=float, default=10.0, help="simulated seconds")
    p.add_argument("--command", type=parse_command, help="fixed command vx,vy,yaw (default: the task's sampling)")
    p.add_argument("--video", help="write an MP4 of robot 0 (offscreen, MUJOCO_GL=egl)")
    p.add_argument("--plot", help="write a PNG of one leg's actions, torques, joint velocities and fatigue")
    p.add_argument("--gait", help="write a PNG of robot 0's foot-contact timeline and print its gait figures")
    p.add_argument("--viewer", action="store_true", help="MuJoCo's interactive viewer (needs a display)")
    p.add_argument("--nominal", action="store_true",
                   help="the exported scene's robot, as deploy_mujoco.py runs it: no mass, friction, joint or fatigue randomization")
    p.add_argument("--log_root", default=str(LOG_ROOT))
    add_policy_args(p)
    p.set_defaults(num_envs=16)
    return p.parse_args(argv)


def check_outputs(args) -> None:
    for out in (args.video, args.plot, args.gait):
        if out and not Path(out).resolve().parent.is_dir():
            raise ConfigError(f"Folder of '{out}' does not exist; create it or choose another path.")
    if args.viewer and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise ConfigError("--viewer needs a display (DISPLAY is not set); use --video out.mp4 instead.")


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        check_outputs(args)
        source, settings = from_command_line(args)
        env, policy, path = load(source, settings, NOMINAL if args.nominal else [])
        if source.export is not None:
            print(f"Loaded the exported policy in {path}")
        else:
            print(f"Loaded {path}; exported to {export_policy(policy, env, path.parent / 'exported')}")
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    summary, trace = Summary(robots=env.num_envs, seconds=args.seconds), {}
    video = VideoRecorder(env, args.video, args.seconds) if args.video else None
    viewer = Viewer(env, args.command) if args.viewer else None
    ok = False
    try:
        play(env, policy, args.seconds, args.command, summary, trace, video, viewer)
        ok = True
    finally:
        if video is not None:
            video.close(ok)
        if viewer is not None:
            viewer.close()
    print(summary.table())
    if video is not None:
        print(f"Video: {args.video} ({video.frames} frames at {FPS} fps)")
    if args.plot:
        plot_leg(trace, args.plot, env.joint_names)
        print(f"Plot: {args.plot}")
    if args.gait:
        print(report_gait(trace, args.gait, args.command))
    return 0


if __name__ == "__main__":
    sys.exit(main())
