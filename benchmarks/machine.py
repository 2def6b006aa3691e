"""
What a benchmark ran on: the CPU model and its widest vector extension, the GPU where one is used, torch's threads.

Ratios between algorithms move with the CPU (OMNet's env-step time relative to SAC-20's was 1.03 on an Intel Xeon with
AVX-512 and 1.26 on an AMD EPYC without it), so every benchmark header and JSON names it.
"""

import platform
from pathlib import Path
from typing import Any

import torch as th

#: vector extensions, widest first, as /proc/cpuinfo's flags spell them (x86: "flags", Arm: "Features")
VECTOR_EXTENSIONS: tuple[tuple[str, str], ...] = (
    ("avx512f", "AVX-512"),
    ("avx2", "AVX2"),
    ("avx", "AVX"),
    ("sse4_2", "SSE4.2"),
    ("sve2", "SVE2"),
    ("sve", "SVE"),
    ("asimd", "NEON"),
)


def cpu_model(cpuinfo: str) -> str:
    """
    :param cpuinfo: the text of /proc/cpuinfo ("" where there is none)
    :return: the CPU's model name (its first core's), else what ``platform`` knows
    """
    for line in cpuinfo.splitlines():
        key, _, value = line.partition(":")
        if key.strip() in ("model name", "Model", "Hardware") and value.strip():
            return value.strip()
    return platform.processor() or platform.machine() or "unknown CPU"


def vector_extension(cpuinfo: str) -> str:
    """
    :param cpuinfo: the text of /proc/cpuinfo ("" where there is none)
    :return: the widest vector extension the CPU reports; where /proc/cpuinfo says nothing, the one torch's kernels
        were dispatched to (``torch.backends.cpu.get_cpu_capability()``)
    """
    flags: set[str] = set()
    for line in cpuinfo.splitlines():
        key, _, value = line.partition(":")
        if key.strip() in ("flags", "Features"):
            flags.update(value.split())
    for flag, name in VECTOR_EXTENSIONS:
        if flag in flags:
            return name
    return f"torch dispatch {th.backends.cpu.get_cpu_capability()}"


def describe(device: str = "cpu") -> dict[str, Any]:
    """
    :param device: the device the benchmark ran on (``"cpu"`` or ``"cuda"``)
    :return: ``cpu``, ``vector_extension``, ``gpu`` (``None`` on the CPU), ``torch_threads`` and ``torch``
    """
    path = Path("/proc/cpuinfo")
    cpuinfo = path.read_text() if path.is_file() else ""
    return {
        "cpu": cpu_model(cpuinfo),
        "vector_extension": vector_extension(cpuinfo),
        "gpu": th.cuda.get_device_name() if device == "cuda" else None,
        "torch_threads": th.get_num_threads(),
        "torch": th.__version__,
    }


def summary(machine: dict[str, Any]) -> str:
    """:return: a :func:`describe` record in one line, for a table's header"""
    gpu = f", {machine['gpu']}" if machine["gpu"] else ""
    return (
        f"{machine['cpu']} ({machine['vector_extension']}){gpu}, {machine['torch_threads']} torch threads, "
        f"torch {machine['torch']}"
    )
