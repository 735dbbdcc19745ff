"""The base install (no vision extra) trains the classifiers and runs a campaign with them.

Each command runs in a fresh interpreter in which `import cv2` (and jax, optax, equinox) fails, as without the
extra. It runs where the extra is absent (`.ci/run`'s base-install leg, where those imports fail for real): with
the extra installed it would repeat the same training the suite's other tests do, at 15 s.
"""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from tests.conftest import REPO, TINY_TRAINING, small_campaign

WITHOUT_EXTRAS = """
import sys
for name in ("cv2", "jax", "optax", "equinox"):
    sys.modules[name] = None  # importing it raises ImportError, as without the vision extra
from pih.cli import main
sys.argv = ["pih", *sys.argv[1:]]
main()
"""


def pih_without_extras(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", WITHOUT_EXTRAS, *args], cwd=REPO, capture_output=True, text=True,
                          timeout=300)  # fmt: skip


@pytest.mark.skipif(importlib.util.find_spec("cv2") is not None, reason="the base-install leg of .ci/run runs it")
def test_train_and_run_a_classifier_without_the_vision_extra(tmp_path: Path) -> None:
    config = {**TINY_TRAINING, "out": "minute", "dataset": {"samples_per_class": 4, "train_per_class": 3},
              "searches": {"grid": {"C": [10.0], "gamma": [10.0]}}}  # fmt: skip
    path = tmp_path / "minute.yaml"
    path.write_text(yaml.safe_dump(config))
    models = tmp_path / "models"
    out = tmp_path / "anywhere"  # --out is the user's: any folder, not only inside the models folder
    trained = pih_without_extras("train", str(path), "--models", str(models), "--out", str(out), "--jobs", "2")
    assert trained.returncode == 0, trained.stderr
    assert (out / "grid_svm.skops").is_file() and (out / "grid_svm.json").is_file()

    (models / "minute").mkdir(parents=True)
    for name in ("grid_svm.skops", "grid_svm.json"):
        (models / "minute" / name).write_bytes((out / name).read_bytes())
    strategy = {"from": "pv_grid_svm", "params": {"classifier": "minute/grid_svm.skops"}}
    campaign = tmp_path / "campaign.yaml"
    data = small_campaign(trials=1, reference=None, scenario="keyed_60mm", strategies=[strategy],
                          limits={"time_budget_s": 2.0})  # fmt: skip
    campaign.write_text(yaml.safe_dump(data))
    run = pih_without_extras("run", "campaign", str(campaign), "--models", str(models), "--out", str(tmp_path / "r"),
                             "--jobs", "1")  # fmt: skip
    assert run.returncode == 0, run.stderr
    rows = [json.loads(line) for line in (tmp_path / "r" / "trials.jsonl").read_text().splitlines()]
    assert [r["status"] for r in rows] == ["ok"]
