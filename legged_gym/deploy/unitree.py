"""The Unitree Go2 over unitree_sdk2 (CycloneDDS): `rt/lowstate` in, `rt/lowcmd` out.

The SDK orders the 12 motors leg by leg FR, FL, RR, RL (hip, thigh, calf each);
the policy orders its joints as deploy.json's `joint_names` (FL, FR, RL, RR).
Low-level torque mode: every motor in servo mode with kp = 0, the torque in
`tau` and kd = 0, or, for a policy whose Hill stage runs on the motor, its
damping gain in `kd` (the driver applies tau - kd qdot); damping mode: kp = 0,
kd > 0, tau = 0. The robot ignores a `lowcmd` whose CRC is wrong.

`Go2Link.latest` is the newest reading (the real-time loop's); `Go2Link.wait_for_new`
waits for a reading of a tick it has not returned yet (the lockstep loop's, against
go2_dds_sim.py --lockstep).
"""

import struct
import sys
import threading
import time
import types
import zlib
from dataclasses import dataclass
from typing import Optional

import numpy as np

from legged_gym.deploy.observation import RobotState
from legged_gym.utils.errors import ConfigError

SDK_LEGS = ("FR", "FL", "RR", "RL")
SDK_PARTS = ("hip", "thigh", "calf")
NUM_MOTORS = 20  # the message's motor slots; the Go2 uses the first 12
SERVO_MODE = 0x01
LOW_LEVEL_FLAG = 0xFF
HEAD = (0xFE, 0xEF)
INSTALL_HINT = ('pip install -e ".[robot]" && pip install --no-deps unitree-sdk2==1.0.1 '
                '(README, "Deploy on a Go2")')


def import_sdk() -> types.SimpleNamespace:
    """unitree_sdk2py's channels and Go2 messages, or a ConfigError that names the install."""
    # unitree-sdk2 1.0.1, the PyPI release, imports a `b2` subpackage that its wheel lacks
    sys.modules.setdefault("unitree_sdk2py.b2", types.ModuleType("unitree_sdk2py.b2"))
    try:
        from unitree_sdk2py.core import channel
        from unitree_sdk2py.idl import default
        from unitree_sdk2py.idl.unitree_go.msg.dds_ import LowCmd_, LowState_
    except ImportError as err:
        raise ConfigError(f"unitree_sdk2py is not importable ({err}). Install it: {INSTALL_HINT}") from None
    return types.SimpleNamespace(channel=channel, LowCmd_=LowCmd_, LowState_=LowState_,
                                 new_lowcmd=default.unitree_go_msg_dds__LowCmd_,
                                 new_lowstate=default.unitree_go_msg_dds__LowState_)


def sdk_motor_index(joint_names) -> np.ndarray:
    """For each policy joint (e.g. "FL_thigh_joint"), its motor index in the SDK's order."""
    def index(name):
        leg, part = name.split("_")[:2]
        return SDK_LEGS.index(leg) * len(SDK_PARTS) + SDK_PARTS.index(part)
    return np.array([index(n) for n in joint_names])


def state_from_lowstate(msg, motors: np.ndarray) -> RobotState:
    imu = msg.imu_state
    return RobotState(quat=np.array(imu.quaternion, dtype=np.float64), gyro=np.array(imu.gyroscope, dtype=np.float64),
                      acc=np.array(imu.accelerometer, dtype=np.float64),
                      q=np.array([msg.motor_state[i].q for i in motors], dtype=np.float64),
                      qdot=np.array([msg.motor_state[i].dq for i in motors], dtype=np.float64))


# ----- the CRC the robot checks: CRC-32/MPEG-2 over the message's packed 32-bit words ----------
_LOWCMD_LAYOUT = "<4B4IH2x" + "B3x5f3I" * NUM_MOTORS + "4B" + "55Bx2I"  # 812 bytes, crc last


# each byte's bits reversed: CRC-32/MPEG-2 is zlib's CRC-32 on bit-reversed bytes, its register reversed
_BIT_REVERSED = bytes(int(f"{byte:08b}"[::-1], 2) for byte in range(256))


def crc32_words(words) -> int:
    """CRC-32/MPEG-2 (poly 0x04C11DB7, init 0xFFFFFFFF, no reflection) of 32-bit words, most significant bit
    first: Unitree's `crc32_core`, computed by zlib (the byte-wise Python loop cost 0.2 ms a lowcmd, twice a tick)."""
    reflected = zlib.crc32(struct.pack(f">{len(words)}I", *words).translate(_BIT_REVERSED)) ^ 0xFFFFFFFF
    return int(f"{reflected:032b}"[::-1], 2)


def lowcmd_crc(cmd) -> int:
    """The CRC of a LowCmd_ as the robot computes it: over its packed little-endian words, the crc word excluded."""
    fields = [*cmd.head, cmd.level_flag, cmd.frame_reserve, *cmd.sn, *cmd.version, cmd.bandwidth]
    for m in cmd.motor_cmd:
        fields += [m.mode, m.q, m.dq, m.tau, m.kp, m.kd, *m.reserve]
    fields += [cmd.bms_cmd.off, *cmd.bms_cmd.reserve, *cmd.wireless_remote, *cmd.led, *cmd.fan, cmd.gpio,
               cmd.reserve, cmd.crc]
    packed = struct.pack(_LOWCMD_LAYOUT, *fields)
    return crc32_words(struct.unpack(f"<{len(packed) // 4}I", packed)[:-1])


@dataclass
class Reading:
    msg: object
    received: float  # time.monotonic() at arrival


class Go2Link:
    """Subscribes `rt/lowstate` (the newest reading and its arrival time) and publishes `rt/lowcmd`."""

    def __init__(self, sdk, joint_names, interface: str, domain: int = 0, publish: bool = True):
        self.sdk = sdk
        self.motors = sdk_motor_index(joint_names)
        sdk.channel.ChannelFactoryInitialize(domain, interface)
        self._arrived = threading.Condition()
        self._reading, self._answered_tick = None, None
        self.received, self.max_gap_s = 0, 0.0
        self._sub = sdk.channel.ChannelSubscriber("rt/lowstate", sdk.LowState_)
        self._sub.Init(self._on_lowstate, 10)
        self._pub = None
        if publish:
            self._pub = sdk.channel.ChannelPublisher("rt/lowcmd", sdk.LowCmd_)
            self._pub.Init()
        self._cmd = sdk.new_lowcmd()
        self._cmd.head = list(HEAD)
        self._cmd.level_flag = LOW_LEVEL_FLAG

    def _on_lowstate(self, msg) -> None:
        now = time.monotonic()
        with self._arrived:
            if self._reading is not None:
                self.max_gap_s = max(self.max_gap_s, now - self._reading.received)
            self._reading = Reading(msg, now)
            self.received += 1
            self._arrived.notify_all()

    def latest(self):
        with self._arrived:
            return self._reading

    def wait_for_new(self, timeout_s: float) -> Optional[Reading]:
        """The newest reading once its `tick` differs from the last one this returned, or None after timeout_s.
        go2_dds_sim.py in lockstep republishes a state whose lowcmd is late; answering it twice would put a
        second lowcmd in flight, one state behind, for the rest of the run."""
        with self._arrived:
            fresh = self._arrived.wait_for(
                lambda: self._reading is not None and self._reading.msg.tick != self._answered_tick, timeout_s)
            if not fresh:
                return None
            self._answered_tick = self._reading.msg.tick
            return self._reading

    def wait_for_state(self, timeout_s: float) -> Reading:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if (reading := self.latest()) is not None:
                return reading
            time.sleep(0.01)
        raise ConfigError(f"no rt/lowstate arrived in {timeout_s:.0f} s: is the robot (or go2_dds_sim.py) on "
                          "this network interface and DDS domain?")

    def send(self, tau: np.ndarray, kd=0.0) -> None:
        """Torque mode (kd = 0), torque with the Hill stage's damping (kd per joint, `MotorCommand`), or damping
        mode (tau = 0, kd > 0) on the policy's joints."""
        if self._pub is None:
            return
        kd = np.broadcast_to(np.asarray(kd, dtype=np.float64), (len(self.motors),))
        for j, i in enumerate(self.motors):
            m = self._cmd.motor_cmd[i]
            m.mode, m.q, m.dq, m.kp, m.kd, m.tau = SERVO_MODE, 0.0, 0.0, 0.0, float(kd[j]), float(tau[j])
        self._cmd.crc = lowcmd_crc(self._cmd)
        self._pub.Write(self._cmd)


def release_sport_mode(sdk) -> None:
    """Switch off Unitree's sport-mode service, which otherwise sends its own lowcmd (firmware of the SDK 1.0 era)."""
    from unitree_sdk2py.go2.robot_state.robot_state_client import RobotStateClient
    client = RobotStateClient()
    client.SetTimeout(3.0)
    client.Init()
    code = client.ServiceSwitch("sport_mode", False)
    if code != 0:
        raise ConfigError(f"releasing sport mode failed (code {code}): switch the sport_mode service off another "
                          "way (Unitree's app), then run without --release_sport_mode.")
