"""Task registry: task names map to (task class, env config, train config)."""

import difflib
from dataclasses import dataclass
from typing import Callable, Optional

from legged_gym.utils.config import apply_overrides
from legged_gym.utils.errors import ConfigError


@dataclass
class TaskSpec:
    task_class: type
    env_cfg: Callable  # () -> env config dataclass
    train_cfg: Optional[Callable] = None  # () -> train config dataclass


class TaskRegistry:
    def __init__(self):
        self._tasks: dict[str, TaskSpec] = {}

    def register(self, name: str, task_class: type, env_cfg: Callable, train_cfg: Optional[Callable] = None) -> None:
        self._tasks[name] = TaskSpec(task_class, env_cfg, train_cfg)

    @property
    def names(self) -> list[str]:
        return sorted(self._tasks)

    def spec(self, name: str) -> TaskSpec:
        if name not in self._tasks:
            close = difflib.get_close_matches(name, self.names, n=1)
            hint = f" Did you mean '{close[0]}'?" if close else ""
            raise ConfigError(f"Unknown task '{name}'.{hint} Registered tasks: {', '.join(self.names)}.")
        return self._tasks[name]

    def get_env_cfg(self, name: str, overrides=()):
        cfg = self.spec(name).env_cfg()
        cfg.name = name
        apply_overrides(cfg, overrides)
        return cfg

    def get_train_cfg(self, name: str):
        spec = self.spec(name)
        if spec.train_cfg is None:
            raise ConfigError(f"Task '{name}' has no training config registered.")
        return spec.train_cfg()

    def make_env(self, name: str, env_cfg=None, overrides=(), device: str = "cpu"):
        """Build task `name` from its registered config (or `env_cfg`), with `key=value` overrides."""
        if env_cfg is None:
            env_cfg = self.get_env_cfg(name, overrides)
        return self.spec(name).task_class(env_cfg, device=device)


task_registry = TaskRegistry()
