"""The run log: what is written reads back, also from a file cut short; it names the export and the machine."""

import os

import numpy as np
import pytest

from legged_gym.deploy.run_log import RunLogWriter, open_run, read_run_log, run_metadata
from legged_gym.deploy.spec import load_spec
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.runs import pretrained_policy_dir

POLICY = pretrained_policy_dir("go2_sata_robot")


def write(path, ticks: int, close: bool = True):
    log = RunLogWriter(path, run_metadata(POLICY, load_spec(POLICY), ["deploy_go2.py", "--pretrained"]))
    for k in range(ticks):
        log.tick(k * 0.005, {"mode": "policy", "q": np.full(12, 0.1 * k), "obs": np.ones(3) if k % 4 == 0 else None})
    log.event(0.5, "safety", "remote: damping (L2+B)")
    if close:
        log.close()
    return path


def test_ticks_events_and_metadata_read_back(tmp_path):
    log = read_run_log(write(tmp_path / "run.mcap", 200))
    assert log.complete and len(log.ticks) == 200 and log.t[-1] == pytest.approx(0.995)
    assert log.series("q")[10] == pytest.approx(np.full(12, 1.0)) and log.series("q").shape == (200, 12)
    obs = log.series("obs")
    assert obs.shape == (200, 3) and np.isnan(obs[1]).all() and (obs[4] == 1).all()  # null where absent
    assert log.events == [{"t": 0.5, "kind": "safety", "text": "remote: damping (L2+B)"}]
    m = log.metadata
    assert m["task"] == "go2_sata_robot" and len(m["deploy_json_sha256"]) == len(m["policy_sha256"]) == 64
    assert m["host"] and m["argv"] == "deploy_go2.py --pretrained" and open_run(tmp_path / "run.mcap")[1] == POLICY


def test_a_file_cut_mid_record_reads_back_up_to_the_cut(tmp_path):
    path = write(tmp_path / "cut.mcap", 400, close=False)
    size = path.stat().st_size
    os.truncate(path, size // 2 + 3)  # mid-record, no footer: what SIGKILL leaves
    log = read_run_log(path)
    assert not log.complete and 150 < len(log.ticks) < 250 and np.allclose(np.diff(log.t), 0.005)


def test_open_run_names_the_fix_for_a_missing_log_or_export(tmp_path):
    with pytest.raises(ConfigError, match="deploy_go2.py prints"):
        open_run(tmp_path / "none.mcap")
    with pytest.raises(ConfigError, match="give it with --policy"):
        open_run(write(tmp_path / "run.mcap", 2), policy=tmp_path)
