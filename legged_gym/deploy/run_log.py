"""A robot-side run's record, every tick, as an MCAP file: one writer the control loop calls, one reader the
figures and the replay use.

Why MCAP: it is the log format of Foxglove Studio (open the file there and plot any field by name) and has a
well-kept Python library (`mcap`, also `mcap` the command line tool); its messages here are JSON objects with
a JSON schema, so `python -c "from mcap.reader import make_reader"` or any JSON tool reads them too. The file
is written without chunks and flushed every `FLUSH_S`, so Ctrl-C, a crash or SIGKILL lose at most that last
second: what is on disk reads back (`read_run_log`), only the closing index is missing (`mcap recover` adds
one for tools that want it).

Topics: `/tick`, every control tick (the lowstate as read, the observation and action at policy ticks, the
lowcmd sent, the command, the mode, the loop's timing); `/event`, what happened when (mode changes, safety
triggers and warnings, remote warnings). Metadata `run`: the export (its folder, task and the sha256 of its
deploy.json and policy file), the machine, the versions and the command line.
"""

import hashlib
import json
import platform
import struct
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from mcap.exceptions import McapError
from mcap.records import Channel, Footer, Message, Metadata
from mcap.stream_reader import StreamReader
from mcap.writer import Writer

from legged_gym.utils.errors import ConfigError
from legged_gym.utils.machine import cpu_model

FLUSH_S = 1.0
DECIMALS = 6  # floats as written: micro-radians, micro-newton-metres
TOPICS = ("/tick", "/event")


def _sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def run_metadata(export_dir: Path, spec: dict, argv=None) -> dict:
    """What names a run: the export (hashes of deploy.json and the policy file), the machine, the versions."""
    import mujoco
    import torch
    return {"export": str(Path(export_dir).resolve()), "task": str(spec.get("task")),
            "deploy_json_sha256": _sha256(Path(export_dir) / "deploy.json"),
            "policy_sha256": _sha256(Path(export_dir) / spec["policy"]["torchscript"]),
            "host": platform.node(), "platform": platform.platform(), "cpu": cpu_model(),
            "python": platform.python_version(), "mujoco": mujoco.__version__, "torch": torch.__version__,
            "argv": " ".join(sys.argv if argv is None else argv),
            "started": time.strftime("%Y-%m-%dT%H:%M:%S%z")}



def _plain(value):
    """JSON-ready: arrays as lists of rounded floats."""
    if isinstance(value, np.ndarray):
        return np.round(value.astype(np.float64), DECIMALS).tolist()
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (np.floating, float)):
        return round(float(value), DECIMALS)
    if isinstance(value, np.integer):
        return int(value)
    return value


class RunLogWriter:
    """`tick` once per control tick and `event` when something happens; `close` at the end (optional: a file
    never closed still reads back but for its last second)."""

    def __init__(self, path: Path, metadata: dict):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = open(self.path, "wb")
        self._writer = Writer(self._file, use_chunking=False)
        self._writer.start(profile="", library="legged_gym_sata")
        schema = self._writer.register_schema(name="legged_gym.Record", encoding="jsonschema",
                                              data=json.dumps({"type": "object"}).encode())
        self._channels = {topic: self._writer.register_channel(topic=topic, message_encoding="json",
                                                               schema_id=schema) for topic in TOPICS}
        self._writer.add_metadata("run", {k: str(v) for k, v in metadata.items()})
        self._file.flush()
        self._flushed = time.monotonic()
        self.ticks = 0

    def _write(self, topic: str, t: float, record: dict) -> None:
        stamp = int(round(t * 1e9))
        self._writer.add_message(channel_id=self._channels[topic], log_time=stamp, publish_time=stamp,
                                 data=json.dumps(_plain(record), separators=(",", ":")).encode())
        if time.monotonic() - self._flushed >= FLUSH_S:
            self._file.flush()
            self._flushed = time.monotonic()

    def tick(self, t: float, record: dict) -> None:
        self._write("/tick", t, {"t": t, **record})
        self.ticks += 1

    def event(self, t: float, kind: str, text: str) -> None:
        self._write("/event", t, {"t": t, "kind": kind, "text": text})

    def close(self) -> None:
        if not self._file.closed:
            self._writer.finish()
            self._file.close()


@dataclass
class RunLog:
    metadata: dict
    ticks: list[dict]
    events: list[dict]
    complete: bool  # False: the file ends mid-run (Ctrl-C before close, a crash, SIGKILL)

    def series(self, name: str) -> np.ndarray:
        """(ticks, ...) one field over the run; ticks where it is absent (null) are NaN."""
        values = [tick.get(name) for tick in self.ticks]
        shape = np.shape(next((v for v in values if v is not None), np.nan))
        return np.array([np.full(shape, np.nan) if v is None else v for v in values], dtype=np.float64)

    @property
    def t(self) -> np.ndarray:
        return self.series("t")


def read_run_log(path: Path) -> RunLog:
    """Every message on disk, also from a file cut short (its last, partly written record is dropped)."""
    topics, metadata, ticks, events, complete = {}, {}, [], [], False
    with open(path, "rb") as f:
        records = StreamReader(f, skip_magic=False).records
        while True:
            try:
                record = next(records)
            except StopIteration:
                break
            except (McapError, EOFError, struct.error):  # cut short: what came before stands
                break
            if isinstance(record, Footer):
                complete = True
            elif isinstance(record, Channel):
                topics[record.id] = record.topic
            elif isinstance(record, Metadata) and record.name == "run":
                metadata = dict(record.metadata)
            elif isinstance(record, Message):
                (ticks if topics.get(record.channel_id) == "/tick" else events).append(json.loads(record.data))
    return RunLog(metadata, ticks, events, complete)


def open_run(path: Path, policy=None) -> tuple[RunLog, Path]:
    """A run log and the export folder it names (or `policy`), with a clear error if either is missing."""
    if not Path(path).is_file():
        raise ConfigError(f"no run log at {path}: deploy_go2.py prints its log's path at the end of a run.")
    log = read_run_log(path)
    export_dir = Path(policy or log.metadata.get("export", ""))
    if not (export_dir / "deploy.json").is_file():
        raise ConfigError(f"the export {export_dir} the log names is not here: give it with --policy.")
    return log, export_dir
