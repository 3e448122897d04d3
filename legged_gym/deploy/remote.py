"""The Go2's wireless remote: lowstate's 40 bytes -> buttons and sticks -> the policy's command; the key map.

Key map (buttons held together; Unitree's own Go2 remote also damps on L2 + B):

    L2 + A        start the policy: from lying, it stands the robot up
    L2 + B        damping mode, latched by the safety layer until the program ends
    L2 + select   end the run: a second of damping, then the program exits

Sticks, each past `DEADZONE` and scaled so that full deflection reaches the end of the command range the policy
was trained with (deploy.json's `commands`): left stick forward/back -> vx, left stick right -> -vy, right
stick right -> -yaw (clockwise), the turn rate no more than training asked for at that speed (deploy.json's
`commands.max_turn_accel`). The command follows the sticks at most `RATE_LIMIT` per second; sticks
released -> 0, the robot stands. A reading that is not a remote's (short, NaN, a stick beyond +-1) counts as
sticks released and no buttons, with a warning.

The same bytes come from a robot's remote, from Unitree's simulator bridge (a gamepad), from the DDS stand-in's
scripted remote and from a keyboard (`encode`, `Keyboard`): one path into the controller.
"""

import struct
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from legged_gym.robots.go2 import REMOTE_BUTTONS, REMOTE_SIZE, REMOTE_STICKS
from legged_gym.utils.errors import ConfigError

KEY_MAP = {"start": ("L2", "A"), "damping": ("L2", "B"), "end": ("L2", "select")}
DEADZONE = 0.1  # of full deflection
RATE_LIMIT = np.array([1.0, 1.0, 2.0])  # [m/s per s, m/s per s, rad/s per s]
STICK_LIMIT = 1.0 + 1e-3  # a float32 stick reading beyond this is not a stick's


@dataclass(frozen=True)
class RemoteReading:
    buttons: frozenset = frozenset()
    sticks: dict = field(default_factory=lambda: dict.fromkeys(REMOTE_STICKS, 0.0))
    warning: Optional[str] = None

    def pressed(self, action: str) -> bool:
        """Whether the key map's combination for `action` ("start", "damping", "end") is held."""
        return all(b in self.buttons for b in KEY_MAP[action])


def decode(data) -> RemoteReading:
    """lowstate.wireless_remote (bytes or a list of 40 ints) as buttons held and stick positions."""
    raw = bytes(bytearray(data))
    if len(raw) != REMOTE_SIZE:
        return RemoteReading(warning=f"remote: {len(raw)} bytes, not {REMOTE_SIZE}; sticks released, no buttons")
    sticks = {name: struct.unpack_from("<f", raw, at)[0] for name, at in REMOTE_STICKS.items()}
    bad = [name for name, v in sticks.items() if not abs(v) <= STICK_LIMIT]  # NaN fails too
    if bad:
        return RemoteReading(warning=f"remote: stick {', '.join(bad)} reads "
                                     f"{', '.join(f'{sticks[b]:.3g}' for b in bad)}; sticks released, no buttons")
    bits = int.from_bytes(raw[2:4], "little")
    return RemoteReading(frozenset(b for i, b in enumerate(REMOTE_BUTTONS) if bits >> i & 1), sticks)


def encode(buttons=(), **sticks: float) -> bytes:
    """The 40 bytes a remote sends with `buttons` held and sticks at `sticks` (lx, rx, ry, ly; 0 if not given)."""
    raw = bytearray(REMOTE_SIZE)
    unknown = set(buttons) - set(REMOTE_BUTTONS) | set(sticks) - set(REMOTE_STICKS)
    if unknown:
        raise ValueError(f"not on the Go2's remote: {sorted(unknown)}")
    raw[2:4] = sum(1 << REMOTE_BUTTONS.index(b) for b in buttons).to_bytes(2, "little")
    for name, at in REMOTE_STICKS.items():
        struct.pack_into("<f", raw, at, float(sticks.get(name, 0.0)))
    return bytes(raw)


def command_ranges(spec: dict) -> np.ndarray:
    """(3, 2) the trained command ranges [vx, vy, yaw] from deploy.json."""
    if "commands" not in spec:
        raise ConfigError("deploy.json has no `commands` ranges (an export from before them), which the remote "
                          "scales its sticks to: export the policy again with play.py, or drive it with --command.")
    c = spec["commands"]
    return np.array([c["lin_vel_x"], c["lin_vel_y"], c["ang_vel_yaw"]], dtype=np.float64)


class StickCommand:
    """Sticks -> (vx, vy, yaw): deadzone, scaled to the trained ranges, the turn rate held under the trained cap on
    centripetal acceleration (`max_turn_accel`, 0: none), rate limited. `update` once per tick."""

    def __init__(self, ranges: np.ndarray, dt: float, max_turn_accel: float = 0.0):
        self.ranges, self.dt, self.max_turn_accel = np.asarray(ranges, dtype=np.float64), dt, max_turn_accel
        self.command = np.zeros(3)

    @classmethod
    def from_spec(cls, spec: dict, dt: float) -> "StickCommand":
        return cls(command_ranges(spec), dt, spec["commands"].get("max_turn_accel", 0.0))

    def target(self, sticks: dict) -> np.ndarray:
        axes = np.array([sticks["ly"], -sticks["lx"], -sticks["rx"]], dtype=np.float64).clip(-1.0, 1.0)
        live = np.sign(axes) * np.maximum(np.abs(axes) - DEADZONE, 0.0) / (1.0 - DEADZONE)
        # forward of centre reaches the range's upper end, backward its lower end (vx: 1.5 and -0.5 m/s)
        target = np.where(live >= 0, live * self.ranges[:, 1], -live * self.ranges[:, 0])
        speed = np.hypot(target[0], target[1])
        if self.max_turn_accel and speed > 0:
            target[2] = np.clip(target[2], -self.max_turn_accel / speed, self.max_turn_accel / speed)
        return target

    def update(self, reading: RemoteReading) -> np.ndarray:
        step = RATE_LIMIT * self.dt
        self.command = self.command + np.clip(self.target(reading.sticks) - self.command, -step, step)
        return self.command


# A keyboard as a remote (deploy_mujoco's viewer, the stand-in's terminal): each press moves a stick a quarter of
# its travel and it stays there, space releases both sticks, and a combination is held for `Keyboard.HOLD_S`
KEY_STICKS = {"w": ("ly", 0.25), "s": ("ly", -0.25), "d": ("lx", 0.25), "a": ("lx", -0.25),
              "e": ("rx", 0.25), "q": ("rx", -0.25)}
KEY_COMBINATIONS = {"g": "start", "b": "damping", "x": "end"}
KEYBOARD_HELP = ("keys: w/s forward/back, a/d left/right, q/e turn left/right (a quarter of the stick each), space "
                 "sticks released; g start (L2+A), b damping (L2+B), x end (L2+select)")


class Keyboard:
    """Key presses in, the remote's bytes out (`remote_bytes`, read as often as the remote is sent)."""

    HOLD_S = 0.3

    def __init__(self):
        self.sticks = dict.fromkeys(REMOTE_STICKS, 0.0)
        self.buttons, self.held_until = (), 0.0

    def press(self, key: str, now: float) -> None:
        key = key.lower()
        if key in KEY_STICKS:
            name, step = KEY_STICKS[key]
            self.sticks[name] = float(np.clip(self.sticks[name] + step, -1.0, 1.0))
        elif key == " ":
            self.sticks = dict.fromkeys(REMOTE_STICKS, 0.0)
        elif key in KEY_COMBINATIONS:
            self.buttons, self.held_until = KEY_MAP[KEY_COMBINATIONS[key]], now + self.HOLD_S

    def remote_bytes(self, now: float) -> bytes:
        return encode(self.buttons if now < self.held_until else (), **self.sticks)


def parse_script(text: str) -> list[tuple[float, bytes]]:
    """A scripted remote, "T:HELD; T:HELD; ...": from T seconds on, HELD ("+"-joined buttons and stick=value, empty:
    nothing) until the next entry; e.g. "0:L2+A; 0.5:; 2:ly=1; 8:; 10:L2+B". For the stand-in's tests and
    rehearsals."""
    script = []
    for entry in filter(None, (e.strip() for e in text.split(";"))):
        at, sep, held = entry.partition(":")
        if not sep:
            raise ConfigError(f"remote script entry {entry!r} has no ':'; write 'T:HELD', e.g. '2:ly=1'")
        try:
            tokens = [tok.strip() for tok in held.split("+") if tok.strip()]
            sticks = {k: float(v) for k, _, v in (tok.partition("=") for tok in tokens if "=" in tok)}
            script.append((float(at), encode([tok for tok in tokens if "=" not in tok], **sticks)))
        except ValueError as err:
            raise ConfigError(f"remote script entry {entry!r}: {err}; write 'T:BUTTON+BUTTON+stick=value', "
                              f"buttons {', '.join(REMOTE_BUTTONS)}, sticks {', '.join(REMOTE_STICKS)}") from None
    return sorted(script, key=lambda e: e[0])


def scripted_bytes(script: list[tuple[float, bytes]], t: float) -> bytes:
    """The remote's bytes at t of a parsed script (nothing held before its first entry)."""
    held = encode()
    for at, raw in script:
        if at > t:
            break
        held = raw
    return held
