"""The machine a figure was measured on: timings and evaluations name it (the CPU matters several-fold)."""

import platform
from pathlib import Path
from typing import Optional

VECTOR_FLAGS = ("amx_bf16", "avx512f", "avx2")  # the widest first: what decides the learner's speed


def cpu_model(cpuinfo: Optional[str] = None) -> str:
    """The CPU's name, family and model, and its widest vector unit: 'AMD EPYC (family 23 model 49, avx2)'."""
    try:
        info = (cpuinfo if cpuinfo is not None else Path("/proc/cpuinfo").read_text()).split("\n\n")[0].splitlines()
    except OSError:
        return platform.processor() or "unknown CPU"
    fields = {key.strip(): value.strip() for key, _, value in (line.partition(":") for line in info)}
    flags = fields.get("flags", "").split()
    widest = next((f for f in VECTOR_FLAGS if f in flags), "no avx2")
    return f"{fields.get('model name', 'unknown CPU')} (family {fields.get('cpu family', '?')} model " \
           f"{fields.get('model', '?')}, {widest})"
