"""An exported policy with its observation and actuator: what runs on the robot side, one robot."""

from pathlib import Path

import numpy as np
import torch

from legged_gym.deploy.actuators import MotorCommand, make_actuator
from legged_gym.deploy.observation import SENT_SOURCE, ActuatorState, ObservationBuilder, RobotState
from legged_gym.deploy.spec import load_spec, trained_latency_ms


class Controller:
    """`act` once per policy step on the sensors' reading, `torques` every physics substep (sim_dt)."""

    def __init__(self, export_dir: Path):
        self.export_dir = Path(export_dir)
        self.spec = load_spec(export_dir)
        self.graph = torch.jit.load(str(self.export_dir / self.spec["policy"]["torchscript"]))
        self.observation = ObservationBuilder(self.spec)
        self.actuator = make_actuator(self.spec)
        c = self.spec["control"]
        self.sim_dt = c["sim_dt"]
        self.substeps = max(int(round(1.0 / (c["policy_frequency"] * self.sim_dt))), 1)
        self.action_clip = c["action_clip"]
        self.trained_latency_ms = trained_latency_ms(self.spec)
        joints = len(self.spec["joint_names"])
        sent = [e["size"] // joints for e in self.spec["observation"]["entries"] if e["source"] == SENT_SOURCE]
        self.sent_frames = max(sent, default=0)
        self._warm_up()
        self.reset()

    def _warm_up(self) -> None:
        """TorchScript optimizes a graph on its first calls (tens of ms): make them before the robot waits."""
        inputs = self.spec["policy"]["inputs"]
        with torch.no_grad():
            for _ in range(3):
                self.graph(torch.zeros(1, inputs["obs"]), torch.zeros(1, inputs["history"]))
                self.graph.estimate_velocity(torch.zeros(1, inputs["history"]))

    def reset(self) -> None:
        self.observation.reset()
        self.actuator.reset()
        self.action = np.zeros(len(self.spec["joint_names"]))
        self.sent = np.zeros((self.sent_frames, len(self.action)))  # the last substeps' sent torques, newest first
        self.velocity_estimate = np.zeros(3)
        self.last_obs = None  # the observation of the last `act`, for the run log

    def act(self, state: RobotState, cmd) -> np.ndarray:
        """The policy's action for this reading; it is held for `substeps` physics substeps."""
        own = ActuatorState(self.actuator.tau, self.actuator.zeta, self.action, self.sent.reshape(-1))
        obs, history = self.observation(state, own, cmd)
        self.last_obs = obs
        with torch.no_grad():
            hist_t = torch.tensor(history[None], dtype=torch.float32)
            action = self.graph(torch.tensor(obs[None], dtype=torch.float32), hist_t)[0].numpy()
            self.velocity_estimate = self.graph.estimate_velocity(hist_t)[0].numpy().astype(np.float64)
        self.action = np.clip(action.astype(np.float64), -self.action_clip, self.action_clip)
        return self.action

    def motor_command(self, q: np.ndarray, qdot: np.ndarray) -> MotorCommand:
        """One substep's command to the motor drivers for the held action."""
        command = self.actuator.step(self.action, q, qdot)
        if self.sent_frames:
            self.sent = np.vstack([command.tau[None], self.sent[:-1]])
        return command
