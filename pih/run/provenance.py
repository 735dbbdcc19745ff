"""What a run directory records about where its rows came from: the resolved campaign and its hash, code and
library versions, host, paths and times. Versions are read from package metadata, so nothing is imported."""

from __future__ import annotations

import datetime as dt
import hashlib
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
