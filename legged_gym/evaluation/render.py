"""What play.py draws: a video of robot 0, one leg's traces as a figure, and MuJoCo's interactive viewer."""

from pathlib import Path

import numpy as np

from legged_gym.sim.batch_sim import build_spec

FPS = 30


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
