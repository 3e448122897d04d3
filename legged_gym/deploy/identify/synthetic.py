"""A synthetic Go2 on the stand: known joints and latency, encoders with noise, and the excitation loop as the
robot runs it, written as a run log the fit reads like a real one.

The physics is the fit's own (`model.FIT_DT`): this robot proves the estimator, the excitation and the
noise's effect, not MuJoCo's fidelity to a Go2. (At a 0.5 ms step, the fit's 1 ms discretization alone moved
the armature by 1 % and friction loss by 0.5 %, more than 60 s of data's interval.) Each 5 ms tick the loop
reads the encoders (the true state plus noise, quantized), computes the excitation's torque and sends it;
the motors apply it `latency_s` later (rounded to the physics step), scaled by the motor strength, until the
next command lands.

Encoder noise: `encoders.EncoderNoise`, the Go2's encoders as assumed.
"""

import json
from dataclasses import asdict
from pathlib import Path

import mujoco
import numpy as np
from tqdm import tqdm

from legged_gym.deploy.encoders import EncoderNoise
from legged_gym.deploy.identify.excitation import Excitation, ExcitationCfg
from legged_gym.deploy.identify.model import FIT_DT, JointModel, Layout, apply, export_scene, hung_spec
from legged_gym.deploy.run_log import RunLogWriter, run_metadata
from legged_gym.deploy.spec import load_spec

SIM_DT = FIT_DT
EXCITE_MODE = "excite"  # the run log's `mode` while the excitation runs


def hung_robot(export_dir: Path, spec: dict, joints: JointModel) -> tuple[mujoco.MjModel, Layout]:
    model = apply(hung_spec(export_scene(export_dir, spec), SIM_DT), spec["joint_names"], joints).compile()
    return model, Layout.of(model, spec["joint_names"])


def tick_record(q, dq, tau, applied, mode: str) -> dict:
    """A tick as the robot loop logs it: the hung base reads upright and still, the feet carry nothing."""
    n = len(q)
    return {"mode": mode, "q": q, "dq": dq, "tau_est": applied, "quat": np.array([1.0, 0.0, 0.0, 0.0]),
            "gyro": np.zeros(3), "acc": np.array([0.0, 0.0, 9.81]), "foot_force": np.zeros(4), "tau": tau,
            "kd": np.zeros(n), "age_ms": 0.0}


def simulate_run(export_dir: Path, joints: JointModel, log_path: Path, cfg: ExcitationCfg = ExcitationCfg(),
                 noise: EncoderNoise = EncoderNoise(), seed: int = 0, progress: bool = False) -> Path:
    """The excitation on the synthetic robot `joints`, logged to `log_path` (the truth in the log's metadata,
    `synthetic_truth`, which a fit never reads)."""
    spec = load_spec(export_dir)
    excitation = Excitation(cfg, spec)
    model, layout = hung_robot(export_dir, spec, joints)
    data = mujoco.MjData(model)
    data.qpos[layout.qadr] = excitation.hold
    mujoco.mj_forward(model, data)
    tick_dt = spec["control"]["sim_dt"]
    substeps, lag = int(round(tick_dt / SIM_DT)), int(round(joints.latency_s / SIM_DT))
    ticks, rng = int(round(cfg.seconds / tick_dt)), np.random.default_rng(seed)
    sent = np.zeros((ticks, len(layout.qadr)))
    meta = run_metadata(export_dir, spec, ["synthetic", str(log_path)])
    meta |= {"excitation": json.dumps(cfg.to_dict()), "synthetic_truth": json.dumps(asdict(joints)),
             "encoder_noise": json.dumps(asdict(noise))}
    log = RunLogWriter(log_path, meta)
    for k in tqdm(range(ticks), desc="synthetic robot", unit="tick", disable=not progress, mininterval=1.0):
        q, dq = noise.read(data.qpos[layout.qadr], data.qvel[layout.dadr], rng)
        sent[k] = excitation.torque(k * tick_dt, q, dq)
        for i in range(k * substeps, (k + 1) * substeps):
            landed = (i - lag) // substeps  # the newest command at the motors
            data.ctrl[layout.actuators] = sent[landed] if landed >= 0 else 0.0
            mujoco.mj_step(model, data)
        log.tick(k * tick_dt, tick_record(q, dq, sent[k], data.actuator_force[layout.actuators], EXCITE_MODE))
    log.close()
    return Path(log_path)
