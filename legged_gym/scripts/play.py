"""Roll out a trained policy at full capacity; video, torque plot, viewer; export it for deployment.

    python legged_gym/scripts/play.py --task=go2_sata [--load_run RUN] [--checkpoint N | --policy DIR | --pretrained]
        [--num_envs 16] [--seconds 10] [--command 1.0,0,0] [--nominal] [--video out.mp4] [--plot out.png]
        [--gait gait.png] [--viewer]

Deployment conditions: G = 1 (tau_end, f_end, full-capacity rewards), the
actor sees the estimated velocity, no pushes, no action/observation loss, no
observation noise; `--nominal` also drops the robot's randomization (masses,
friction, initial joints and fatigue), as deploy_mujoco.py runs it. The policy
is exported to <run>/exported/ (see legged_gym/utils/export.py) and a summary
table is printed. `--policy` plays an exported folder instead of a checkpoint,
`--pretrained` the one shipped in resources/policies/<task>/.
"""

import os
import sys
from pathlib import Path

if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
    os.environ.setdefault("MUJOCO_GL", "egl")  # offscreen video; read when mujoco is first imported

import numpy as np
import torch

from legged_gym.metrics.falls import FallDetector
from legged_gym.evaluation.gait import coherent, foot_contacts, gait_figures, plot_timeline
from legged_gym.evaluation.conditions import NOMINAL
from legged_gym.evaluation.policies import add_policy_args, from_command_line, load
from legged_gym.metrics.summary import Summary
from legged_gym.utils import cli
from legged_gym.utils.cli import parse_command
from legged_gym.utils.errors import ConfigError
from legged_gym.sim.batch_sim import build_spec
from legged_gym.deploy.export import export_policy
from legged_gym.utils.progress import progress
from legged_gym.utils.runs import LOG_ROOT

FPS = 30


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


class VideoRecorder:
    """Robot 0 through the model's tracking camera, to a temporary file renamed when complete.

    It draws a copy of the scene whose ground is only the terrain within VIEW_HALF_M of the robot,
    rebuilt when the robot walks out of its middle: drawing the whole heightfield took 0.57 s a frame.
    """

    VIEW_HALF_M = 6.0

    def __init__(self, env, path: str, seconds: float, width=640, height=480):
        import imageio.v2 as imageio
        self.env, self.path, self.size = env, Path(path), (height, width)
        self.renderer, self.centre = None, None
        self.tmp = self.path.with_name(f".{self.path.stem}.part{self.path.suffix}")
        self.writer = imageio.get_writer(self.tmp, fps=FPS, codec="libx264", macro_block_size=8)
        self.frames, self.next_t, self.max_frames = 0, 0.0, int(round(seconds * FPS))

    def maybe_capture(self, t: float) -> None:
        import mujoco
        if t + 1e-9 < self.next_t or self.frames >= self.max_frames:
            return
        xy = self.env.sim.qpos[0, 0:2]
        if self.centre is None or np.abs(xy - self.centre).max() > self.VIEW_HALF_M / 2:
            self._build_view(xy)
        self.data.qpos[:], self.data.qvel[:] = self.env.sim.qpos[0], self.env.sim.qvel[0]
        mujoco.mj_forward(self.model, self.data)
        self.renderer.update_scene(self.data, camera="track")
        self.writer.append_data(self.renderer.render())
        self.frames += 1
        self.next_t += 1.0 / FPS

    def _build_view(self, xy: np.ndarray) -> None:
        import mujoco
        cfg = self.env.cfg
        view = self.env.terrain.window(xy, self.VIEW_HALF_M)
        self.model = build_spec(cfg.asset.file, view, cfg.sim.dt).compile()
        self.data = mujoco.MjData(self.model)
        if self.renderer is not None:
            self.renderer.close()
        self.renderer = mujoco.Renderer(self.model, *self.size)
        self.centre = xy.copy()

    def close(self, ok: bool) -> None:
        self.writer.close()
        if self.renderer is not None:
            self.renderer.close()
        if ok:
            self.tmp.replace(self.path)
        else:
            self.tmp.unlink(missing_ok=True)


def run(env, policy, args, summary: Summary, trace: dict, video=None, viewer=None) -> None:
    command = viewer.command if viewer is not None else args.command
    if command is not None:
        env.set_fixed_commands(torch.tensor(command))
    obs = env.get_observations()
    falls = FallDetector(env.num_envs, 0.0)
    t = 0.0
    bar = progress(args.seconds, "play")
    while t < args.seconds:
        if viewer is not None:  # keyboard commands take effect from the next observation
            env.set_fixed_commands(torch.tensor(viewer.command))
        with torch.no_grad():
            actions = policy(obs)
            v_est = policy.estimate_velocity(obs["estimator_history"])
        true_v = env.base_lin_vel.clone()
        obs, _, _, _ = env.step(actions)
        t += env.step_dt
        bar.update(env.step_dt)
        falls.dt = env.step_dt
        falls.update(env.base_height.numpy(), env.termination_flags["flipped"].numpy())
        summary.falls = falls.count
        vel = torch.stack([env.base_lin_vel[:, 0], env.base_lin_vel[:, 1], env.base_ang_vel[:, 2]], 1)
        summary.add(env.commands.numpy(), vel.numpy(), env.actuator.tau.numpy(), env.actuator.zeta.numpy(),
                    (v_est.cpu() - true_v).norm(dim=1).numpy())
        for key, value in (("t", t), ("action", env.actuator.torque_request(actions[0, :3].cpu())),
                           ("tau", env.actuator.tau[0, :3]), ("qdot", env.dof_vel[0, :3]),
                           ("zeta", env.actuator.zeta[0, :3]), ("contacts", foot_contacts(env)[0]),
                           ("dt", env.step_dt)):
            trace.setdefault(key, []).append(np.asarray(value))
        if video is not None:
            video.maybe_capture(t)
        if viewer is not None:
            if not viewer.is_running():
                break
            viewer.sync_from(env)
    bar.close()


def report_gait(trace: dict, path: str, command) -> None:
    """Robot 0's contact timeline after the first 2 s (standing up), as a PNG and its gait figures."""
    dt = float(trace["dt"][-1])
    contacts = np.array(trace["contacts"])[int(round(2.0 / dt)):]
    if len(contacts) < 2:
        print("gait: too short a rollout after the first 2 s; use --seconds 4 or more")
        return
    plot_timeline(contacts, dt, path, title=f"command {command}:")
    f = gait_figures(contacts, dt)
    print(f"gait: duty={','.join(f'{d:.2f}' for d in f['duty'])} diagonal_sync="
          f"{','.join(f'{s:.2f}' for s in f['diagonal_sync'])} alternation={f['alternation']:.2f} "
          f"duty_spread={f['duty_spread']:.2f} three_leg={f['three_leg']:.2f} steps_per_s={f['steps_per_s']:.2f} "
          f"coherent={coherent(f)}")
    print(f"Gait: {path}")


def plot_leg(trace: dict, path: str, joint_names) -> None:
    """The paper's "stomp" style traces for one leg: the policy's torque request (SATA: kappa a) vs tau,
    joint velocity, fatigue."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t = np.array(trace["t"])
    fig, axes = plt.subplots(3, 3, figsize=(12, 7), sharex=True)
    for j in range(3):
        axes[0, j].plot(t, np.array(trace["action"])[:, j], label="policy's request (SATA: kappa a)", alpha=0.7)
        axes[0, j].plot(t, np.array(trace["tau"])[:, j], label="tau (after the actuator)")
        axes[0, j].set_title(joint_names[j])
        axes[1, j].plot(t, np.array(trace["qdot"])[:, j], color="tab:green")
        axes[2, j].plot(t, np.array(trace["zeta"])[:, j], color="tab:red")
    axes[0, 0].set_ylabel("torque [N m]")
    axes[1, 0].set_ylabel("qdot [rad/s]")
    axes[2, 0].set_ylabel("fatigue zeta")
    axes[0, 0].legend(fontsize=8)
    for ax in axes[2]:
        ax.set_xlabel("time [s]")
    fig.tight_layout()
    tmp = Path(path).with_name(f".{Path(path).stem}.part.png")
    fig.savefig(tmp, dpi=100)
    plt.close(fig)
    tmp.replace(path)


class Viewer:
    """MuJoCo's passive viewer on robot 0; arrows change vx / yaw, space stops."""

    def __init__(self, env, command):
        import mujoco
        import mujoco.viewer
        self.model = env.sim.batch.get_model(0)
        self.data = mujoco.MjData(self.model)
        self.command = list(command or [0.0, 0.0, 0.0])  # what the keys have set; the rollout reads it
        self.handle = mujoco.viewer.launch_passive(self.model, self.data, key_callback=self.on_key)

    def on_key(self, key: int) -> None:
        step = {265: (0, 0.1), 264: (0, -0.1), 263: (2, 0.2), 262: (2, -0.2)}  # up, down, left, right
        if key == 32:  # space
            self.command = [0.0, 0.0, 0.0]
        elif key in step:
            axis, delta = step[key]
            self.command[axis] += delta

    def is_running(self) -> bool:
        return self.handle.is_running()

    def close(self) -> None:
        self.handle.close()

    def sync_from(self, env) -> None:
        import mujoco
        env.sim.batch.get_data(0, self.data)
        mujoco.mj_forward(self.model, self.data)
        self.handle.sync()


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
        run(env, policy, args, summary, trace, video, viewer)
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
        report_gait(trace, args.gait, args.command)
    return 0


if __name__ == "__main__":
    sys.exit(main())
