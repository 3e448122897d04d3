"""Run directories, checkpoint and shipped-policy lookup, device checks, with errors that name the fix."""

import pickle
import re
import sys
import zipfile
from datetime import datetime
from pathlib import Path
from typing import Optional

import torch

from legged_gym import LEGGED_GYM_ROOT_DIR
from legged_gym.utils.errors import ConfigError

_MODEL = re.compile(r"model_(\d+)\.pt$")
PRETRAINED_ROOT = Path(LEGGED_GYM_ROOT_DIR) / "resources" / "policies"
LOG_ROOT = Path(LEGGED_GYM_ROOT_DIR) / "logs"  # where train.py writes runs by default
ROBOT_POLICY = "go2_sata_robot"  # the shipped policy for a real Go2: the robot side's --pretrained


def new_run_dir(root: Path, experiment: str, run_name: str) -> Path:
    """A fresh logs/<experiment>/<date_time>[_<run_name>] folder (numbered if that second is taken)."""
    stamp = datetime.now().strftime("%Y-%m-%d_%H-%M-%S")
    return fresh_dir(Path(root) / experiment / (f"{stamp}_{run_name}" if run_name else stamp))


def fresh_dir(path: Path) -> Path:
    """Create `path`, or `path-1`, `path-2`, ... if taken; never reuse a folder."""
    name, n = path.name, 1
    while path.exists():
        path, n = path.with_name(f"{name}-{n}"), n + 1
    path.mkdir(parents=True)
    return path


def checkpoints(run: Path) -> dict[int, Path]:
    """Checkpoints of a run by iteration."""
    found = {}
    for path in Path(run).glob("model_*.pt"):
        match = _MODEL.search(path.name)
        if match:
            found[int(match.group(1))] = path
    return found


def find_checkpoint(root: Path, experiment: str, load_run: Optional[str] = None, checkpoint: int = -1) -> Path:
    """The checkpoint to load: the latest run with checkpoints (or `load_run`), its last (or `checkpoint`)."""
    exp_dir = Path(root) / experiment
    runs = sorted(p for p in exp_dir.glob("*") if p.is_dir()) if exp_dir.is_dir() else []
    if load_run not in (None, "", "-1"):
        run = Path(load_run) if Path(load_run).is_dir() else exp_dir / load_run
        if not run.is_dir():
            names = ", ".join(p.name for p in runs[-5:]) or "none"
            raise ConfigError(f"Run '{load_run}' not found in {exp_dir}. Recent runs: {names}.")
    else:
        with_models = [p for p in runs if checkpoints(p)]
        if not with_models:
            raise ConfigError(f"No run with checkpoints in {exp_dir}. Train first: "
                              f"python legged_gym/scripts/train.py --task={experiment}")
        run = with_models[-1]
    found = checkpoints(run)
    if not found:
        raise ConfigError(f"Run {run} has no model_*.pt checkpoint. Pick another with --load_run.")
    if checkpoint in (None, -1):
        return newest_readable(found)
    if checkpoint not in found:
        raise ConfigError(f"Checkpoint model_{checkpoint}.pt not in {run}. Available: "
                          f"{', '.join(str(i) for i in sorted(found))}.")
    return found[checkpoint]


def newest_readable(found: dict[int, Path]) -> Path:
    """The newest checkpoint whose archive opens; a truncated one (a run killed while saving) is skipped
    with a warning."""
    for iteration in sorted(found, reverse=True):
        path = found[iteration]
        try:
            with zipfile.ZipFile(path):
                return path
        except (zipfile.BadZipFile, OSError) as err:
            print(f"warning: skipping unreadable checkpoint {path} ({err})", file=sys.stderr)
    raise ConfigError(f"No readable checkpoint in {path.parent}. Pick another run with --load_run.")


def resolve_device(name: str) -> str:
    """Validate an rl device string (cpu, cuda, cuda:N) against this machine."""
    if name == "cpu":
        return name
    if not re.fullmatch(r"cuda(:\d+)?", name):
        raise ConfigError(f"Unknown device '{name}'. Use cpu, cuda or cuda:N.")
    if not torch.cuda.is_available():
        raise ConfigError(f"--rl_device {name} requested but this machine has no CUDA device. Use --rl_device cpu.")
    index = int(name.split(":")[1]) if ":" in name else 0
    if index >= torch.cuda.device_count():
        raise ConfigError(f"No CUDA device {index}; this machine has {torch.cuda.device_count()}.")
    return name


def load_checkpoint(runner, path: Path) -> None:
    """runner.load with one-line errors for a checkpoint of other networks or an unreadable file."""
    try:
        runner.load(str(path), map_location=runner.device)
    except RuntimeError as err:
        if any(key in str(err) for key in ("size mismatch", "Missing key", "Unexpected key")):
            raise ConfigError(f"Checkpoint {path} does not fit this task's networks (trained on another task or "
                              f"observation layout). Pick a run of this task with --load_run.") from None
        raise ConfigError(f"Cannot read checkpoint {path} ({err}). Pick another with --checkpoint.") from None
    except (EOFError, OSError, KeyError, ValueError, pickle.UnpicklingError, zipfile.BadZipFile) as err:
        raise ConfigError(f"Cannot read checkpoint {path} ({err}). Pick another with --checkpoint.") from None


def pretrained_policy_dir(task: str) -> Path:
    """The shipped export of a task; ConfigError naming the alternatives when there is none."""
    path = PRETRAINED_ROOT / task
    if not (path / "deploy.json").is_file():
        shipped = sorted(d.name for d in PRETRAINED_ROOT.glob("*") if (d / "deploy.json").is_file())
        raise ConfigError(f"No pretrained policy is shipped for task '{task}' (shipped: {', '.join(shipped) or 'none'}); "
                          "train one with train.py and play it with --load_run, or pass --policy <exported dir>.")
    return path
