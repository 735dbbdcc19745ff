"""The built wheel (not an editable install) carries the shipped configs/ and campaigns/: from any directory,
`pih list campaigns` finds them and `pih run campaign quickstart` runs a shipped campaign by name."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import REPO

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def installed_wheel(tmp_path_factory) -> Path:
    """The wheel of this checkout, installed (without dependencies: they are this venv's) into a folder."""
    folder = tmp_path_factory.mktemp("wheel")
    build = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(folder), str(REPO)],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert build.returncode == 0, build.stderr
    wheel = next(folder.glob("pih-*.whl"))
    site = folder / "site"
    install = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(site),
                              str(wheel)], capture_output=True, text=True, timeout=300)  # fmt: skip
    assert install.returncode == 0, install.stderr
    return site


def pih(site: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if not k.startswith("PIH_")}
    env["PYTHONPATH"] = str(site)
    return subprocess.run([sys.executable, "-m", "pih", *args], capture_output=True, text=True, cwd=cwd, env=env,
                          timeout=300)  # fmt: skip


def test_the_wheel_runs_a_shipped_campaign_by_name_from_anywhere(installed_wheel: Path, tmp_path: Path) -> None:
    shipped = installed_wheel / "pih" / "_project"
    assert (shipped / "configs" / "scenarios" / "round_60mm.yaml").is_file()
    assert (shipped / "campaigns" / "quickstart.yaml").is_file()
    listed = pih(installed_wheel, "list", "campaigns", cwd=Path("/"))
    assert listed.returncode == 0, listed.stderr
    assert (
        listed.stdout.startswith(f"campaigns in {shipped / 'campaigns'}") and "quickstart: 12 trials" in listed.stdout
    )
    out = tmp_path / "run"
    run = pih(installed_wheel, "run", "campaign", "quickstart", "--trials", "1", "--out", str(out), cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip().splitlines()[-1] == str(out)
    assert '"configs": "' + str(shipped / "configs") in (out / "manifest.json").read_text()
