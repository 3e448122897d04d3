"""The remote's bytes -> buttons, sticks and command; the key map; the scripted remote and the keyboard."""

import struct

import numpy as np
import pytest

from legged_gym.deploy.remote import (DEADZONE, RATE_LIMIT, Keyboard, StickCommand, decode, encode, parse_script,
                                      scripted_bytes)
from legged_gym.utils.errors import ConfigError

RANGES = np.array([[-0.5, 1.5], [-0.5, 0.5], [-1.5, 1.5]])


def settled(sticks: StickCommand, raw: bytes, seconds: float = 5.0) -> np.ndarray:
    for _ in range(int(seconds / sticks.dt)):
        command = sticks.update(decode(raw))
    return command


def test_buttons_and_sticks_round_trip_in_unitrees_layout():
    raw = encode(["L2", "A"], ly=0.5, rx=-0.25)
    assert len(raw) == 40 and int.from_bytes(raw[2:4], "little") == (1 << 5) | (1 << 8)  # L2 bit 5, A bit 8
    assert struct.unpack_from("<f", raw, 20)[0] == 0.5 and struct.unpack_from("<f", raw, 8)[0] == -0.25
    reading = decode(list(raw))  # lowstate gives a list of ints
    assert reading.buttons == {"L2", "A"} and reading.pressed("start") and not reading.pressed("damping")
    assert reading.sticks == {"lx": 0.0, "rx": -0.25, "ry": 0.0, "ly": 0.5} and reading.warning is None


def test_full_sticks_reach_the_ends_of_the_trained_ranges_and_released_sticks_stand():
    sticks = StickCommand(RANGES, 0.005)
    assert settled(sticks, encode(ly=1.0, lx=-1.0, rx=1.0)) == pytest.approx([1.5, 0.5, -1.5])
    assert settled(sticks, encode(ly=-1.0)) == pytest.approx([-0.5, 0.0, 0.0])
    assert settled(sticks, encode(ly=DEADZONE * 0.9, rx=-DEADZONE * 0.9)) == pytest.approx([0.0, 0.0, 0.0])


def test_a_fast_command_turns_no_faster_than_training_asked_at_that_speed():
    spec = {"commands": {"lin_vel_x": [-0.5, 1.5], "lin_vel_y": [-0.5, 0.5], "ang_vel_yaw": [-1.5, 1.5],
                         "max_turn_accel": 1.0}}
    sticks = StickCommand.from_spec(spec, 0.005)
    assert settled(sticks, encode(ly=1.0, rx=1.0)) == pytest.approx([1.5, 0.0, -1.0 / 1.5])
    half_forward = 0.5 * (1 - DEADZONE) + DEADZONE
    assert settled(sticks, encode(ly=half_forward, rx=-1.0)) == pytest.approx([0.75, 0.0, 1.0 / 0.75])
    assert settled(sticks, encode(rx=1.0)) == pytest.approx([0.0, 0.0, -1.5])  # in place: the whole range
    del spec["commands"]["max_turn_accel"]  # an export from before the cap
    assert settled(StickCommand.from_spec(spec, 0.005), encode(ly=1.0, rx=1.0)) == pytest.approx([1.5, 0.0, -1.5])


def test_the_command_follows_the_sticks_at_the_rate_limit():
    sticks = StickCommand(RANGES, 0.005)
    first = sticks.update(decode(encode(ly=1.0)))
    assert first[0] == pytest.approx(RATE_LIMIT[0] * 0.005)
    assert settled(sticks, encode(ly=1.0), seconds=0.5)[0] == pytest.approx(0.5, abs=0.01)


@pytest.mark.parametrize("raw, words", [
    (bytes(20), "20 bytes, not 40"),
    (encode(["L2", "A"], ly=float("nan")), "stick ly reads nan"),
    (encode(["L2", "A"], lx=3e38), "stick lx reads 3e+38"),
])
def test_malformed_remote_bytes_give_a_zero_command_no_buttons_and_a_warning(raw, words):
    reading = decode(raw)
    assert words in reading.warning and reading.buttons == frozenset()
    sticks = StickCommand(RANGES, 0.005)
    settled(sticks, encode(ly=1.0))
    assert settled(sticks, raw) == pytest.approx([0.0, 0.0, 0.0])


def test_a_scripted_remote_holds_each_entry_until_the_next():
    script = parse_script("0:L2+A; 0.5:; 2:ly=0.7+rx=-0.2; 8:L2+B")
    assert decode(scripted_bytes(script, 0.2)).pressed("start")
    assert decode(scripted_bytes(script, 1.0)).buttons == frozenset()
    assert decode(scripted_bytes(script, 5.0)).sticks["ly"] == pytest.approx(0.7)
    assert decode(scripted_bytes(script, 9.0)).pressed("damping")
    with pytest.raises(ConfigError, match="T:BUTTON"):
        parse_script("1:Z9")
    with pytest.raises(ConfigError, match="no ':'"):
        parse_script("L2+A")


def test_keyboard_keys_move_sticks_in_quarters_and_hold_a_combination_briefly():
    keyboard = Keyboard()
    for key in "www":
        keyboard.press(key, 0.0)
    keyboard.press("q", 0.0)
    keyboard.press("b", 1.0)
    reading = decode(keyboard.remote_bytes(1.1))
    assert reading.sticks["ly"] == pytest.approx(0.75) and reading.sticks["rx"] == pytest.approx(-0.25)
    assert reading.pressed("damping") and not decode(keyboard.remote_bytes(1.0 + Keyboard.HOLD_S + 0.01)).buttons
    keyboard.press(" ", 2.0)
    assert decode(keyboard.remote_bytes(2.0)).sticks == dict.fromkeys(("lx", "rx", "ry", "ly"), 0.0)


def test_deploy_mujocos_viewer_keys_steer_the_rollout_and_x_ends_it(monkeypatch):
    import mujoco.viewer

    from legged_gym.deploy import sim2sim
    from legged_gym.utils.runs import pretrained_policy_dir

    class Window:  # the viewer, without a display: each sync presses the next key of the script
        def __init__(self, script):
            self.script, self.syncs, self.on_key = script, 0, None

        def is_running(self):
            return True

        def sync(self):
            self.syncs += 1
            if self.syncs in self.script:
                self.on_key(ord(self.script[self.syncs]))

        def close(self):
            pass

    window = Window({1: "W", 2: "W", 3: "W", 400: "X"})  # three quarters forward (1 m/s), then end

    def launch(model, data, key_callback):
        window.on_key = key_callback
        return window
    monkeypatch.setattr(mujoco.viewer, "launch_passive", launch)
    monkeypatch.setattr(sim2sim.time, "sleep", lambda s: None)
    summary = sim2sim.rollout(pretrained_policy_dir("go2_sata_robot"), [0.0, 0.0, 0.0], 10.0, viewer=True)
    assert len(summary.cmd) == 400 and summary.cmd[-1][0, 0] == pytest.approx((0.75 - 0.1) / 0.9 * 1.5)
