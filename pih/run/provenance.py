"""What a run directory records about where its rows came from: the resolved campaign and its hash, code and
library versions, the machine's floating-point identity, host, paths and times. Versions are read from package
metadata, so nothing is imported for them."""

from __future__ import annotations

import datetime as dt
import hashlib
import json
import os
import platform
import socket
import subprocess
import sys
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

import pih
from pih.config import CampaignSpec
from pih.config.project import Project

LIBRARIES = ("mujoco", "numpy", "scikit-learn", "pydantic", "pandas")


def new_manifest(
    spec: CampaignSpec,
    *,
    campaign_file: str | None,
    arms: list[dict[str, Any]],
    project: Project | None = None,
    file_trials: int | None = None,
    selected: list[str] | None = None,
    model_files: dict[str, str] | None = None,
) -> dict[str, Any]:
    """The manifest of a new run: resolved spec, its hash and seed, the arms' facts, versions, host, time.

    `file_trials` is the campaign file's own trial count when `--trials` overrode it; `selected` the labels
    `--strategy` chose (None: all); `model_files` the SHA-256 of each model file the arms read, by path.
    """
    return {
        "pih_manifest": 2,
        "campaign": spec.model_dump(mode="json"),
        "campaign_hash": spec.content_hash(),
        "campaign_file": campaign_file,
        "campaign_file_trials": file_trials if file_trials is not None else spec.trials,
        "selected": selected,
        "seed": spec.seed,
        "arms": arms,
        "paths": {"configs": str(project.configs), "models": str(project.models)} if project else None,
        "model_files": model_files or {},
        "code": code_version(),
        "versions": library_versions(),
        "float_identity": float_identity(),
        "host": {"name": socket.gethostname(), "platform": platform.platform(), "cpus": os.cpu_count()},
        "started": now(),
        "command": sys.argv,
    }


def code_version() -> dict[str, Any]:
    """pih's version, and its git commit and dirty flag when running from a checkout."""
    here = Path(pih.__file__).resolve().parent

    def git(*args: str) -> str | None:
        try:
            out = subprocess.run(["git", "-C", str(here), *args], capture_output=True, text=True, timeout=5)
        except (OSError, subprocess.TimeoutExpired):
            return None
        return out.stdout.strip() if out.returncode == 0 else None

    commit = git("rev-parse", "HEAD") if (here.parent / ".git").exists() else None
    dirty = git("status", "--porcelain", "--untracked-files=no") if commit else None
    return {"version": pih.__version__, "commit": commit, "dirty": bool(dirty) if commit else None,
            "source_sha256": source_hash(here)}  # fmt: skip


def source_hash(package: Path) -> str:
    """SHA-256 of every Python source of the package (names and bytes): what decides whether two runs ran the
    same code, in a checkout or an installed wheel alike, whatever else a commit changed."""
    digest = hashlib.sha256()
    for path in sorted(package.rglob("*.py")):
        digest.update(path.relative_to(package).as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()


def now() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="seconds")


def library_versions() -> dict[str, str | None]:
    """Python's version and each of LIBRARIES': what a manifest records and a Dask worker is checked against."""
    return {"python": platform.python_version(), **{name: library_version(name) for name in LIBRARIES}}


def library_version(name: str) -> str | None:
    """An installed distribution's version, None when it is not installed."""
    try:
        return version(name)
    except PackageNotFoundError:
        return None


# Instruction-set flags that change floating-point results: glibc's libm picks its exp/sin/pow by FMA and AVX2,
# OpenBLAS its kernels by the CPU, MuJoCo's compiled code and numpy's SIMD loops by the extensions present.
_X86_FLAGS = ("sse4_1", "sse4_2", "avx", "avx2", "fma", "fma4", "f16c", "bmi2", "avx_vnni")
_X86_PREFIXES = ("avx512", "amx")
_ARM_FLAGS = ("asimd", "asimdhp", "asimddp", "fphp", "sve", "sve2", "sme")
# Settings that override that dispatch on one machine: GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA alone changes
# 21 of quickstart's 24 rows (libm's exp, sin and pow give other last bits).
FLOAT_ENVIRONMENT = ("GLIBC_TUNABLES", "OPENBLAS_CORETYPE", "MKL_CBWR", "MKL_ENABLE_INSTRUCTIONS",
                     "NPY_DISABLE_CPU_FEATURES", "NPY_ENABLE_CPU_FEATURES")  # fmt: skip


def float_identity(cpuinfo: str | None = None) -> dict[str, Any]:
    """What a trial row's every digit depends on besides code, seed and library versions: the CPU (vendor,
    family, model, name), the instruction-set flags MuJoCo, libm and the BLAS dispatch on, the BLAS numpy
    uses (and the kernel it chose for this CPU), the C library, and any of FLOAT_ENVIRONMENT that is set; with a
    short `hash` of all of it.

    Two machines with the same hash give the same rows bit for bit; two with different hashes may not.
    `cpuinfo` is /proc/cpuinfo's text (read on Linux when None); elsewhere only `platform.machine()` is known.
    """
    if cpuinfo is None:
        try:
            cpuinfo = Path("/proc/cpuinfo").read_text(errors="replace")
        except OSError:
            cpuinfo = ""
    fields: dict[str, str] = {}
    for line in cpuinfo.splitlines():
        if not line.strip():
            break  # the first processor's block: every core of one machine reports the same
        key, _, value = line.partition(":")
        fields.setdefault(key.strip(), value.strip())
    present = set((fields.get("flags") or fields.get("Features") or "").split())
    flags = sorted(f for f in present if f in _X86_FLAGS or f in _ARM_FLAGS or f.startswith(_X86_PREFIXES))
    cpu = " ".join(
        part
        for part in (
            fields.get("vendor_id") or fields.get("CPU implementer"),
            f"family {fields['cpu family']}" if "cpu family" in fields else None,
            f"model {fields['model']}" if fields.get("model", "").isdigit() else None,
            fields.get("model name") or fields.get("CPU part"),
        )
        if part
    )
    libc = " ".join(platform.libc_ver()).strip()
    identity: dict[str, Any] = {"machine": platform.machine(), "cpu": cpu or None, "flags": flags,
                                "blas": blas_identity(), "libc": libc or None}  # fmt: skip
    environment = {name: os.environ[name] for name in FLOAT_ENVIRONMENT if os.environ.get(name)}
    if environment:  # recorded only when set, so an ordinary machine's identity does not depend on the list
        identity["environment"] = environment
    digest = hashlib.sha256(json.dumps(identity, sort_keys=True).encode()).hexdigest()
    return {**identity, "hash": digest[:16]}


def blas_identity() -> str | None:
    """The BLAS numpy was built with and its version, and the kernel it runs on this CPU (threadpoolctl's
    `architecture`, where threadpoolctl is installed): OpenBLAS picks Haswell or SkylakeX code at load time."""
    try:
        import numpy
    except ImportError:
        return None
    config = getattr(numpy.__config__, "CONFIG", {}) or {}
    blas = (config.get("Build Dependencies") or {}).get("blas") or {}
    name = " ".join(str(blas[k]) for k in ("name", "version") if blas.get(k)) or None
    try:
        from threadpoolctl import threadpool_info
    except ImportError:
        return name
    kernels = sorted({str(i["architecture"]) for i in threadpool_info() if i.get("user_api") == "blas"
                      and i.get("architecture")})  # fmt: skip
    return " ".join([name or "blas", *kernels]) if kernels else name
