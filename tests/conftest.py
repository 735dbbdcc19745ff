"""Shared fixtures: a small real campaign written into a temporary folder, using the repo's configs; the tiny
classifiers every test that needs a model shares; a carriage on a scenario for physics tests."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
# Reports in tests write their figures as PNG only (PDF and SVG take twice the PNG's time); the figure tests
# (tests/report/test_figure_check.py) ask for all three. Set here, not in a fixture, so module-scoped runs and
# subprocesses see it too.
os.environ.setdefault("PIH_FIGURE_FORMATS", "png")


def small_campaign(**overrides) -> dict:
    """Four spiral trials from starts within 0.3 mm: real physics, about a second of CPU in all."""
    campaign = {
        "name": "small",
        "seed": 11,
        "trials": 4,
        "scenario": "round_60mm",
        "initial_error": {"position": {"kind": "uniform_disc", "radius_mm": 0.3}},
        "limits": {"time_budget_s": 10.0},
        "strategies": ["spiral_60mm"],
        "reference": {
            "source": "test",
            "strategies": {"Archimedes spiral": {"success_rate": 1.0, "mean_time_s": 228.1}},
        },
    }
    campaign.update(overrides)
    return campaign


@pytest.fixture(autouse=True)
def repo_configs(monkeypatch: pytest.MonkeyPatch) -> Path:
    """Fragments resolve from the repository's configs/, wherever the test writes its campaign."""
    monkeypatch.setenv("PIH_CONFIGS", str(REPO / "configs"))
    return REPO / "configs"


@pytest.fixture
def write_campaign(tmp_path: Path):
    def write(data: dict | str, name: str = "campaign.yaml") -> Path:
        path = tmp_path / name
        path.write_text(data if isinstance(data, str) else yaml.safe_dump(data, sort_keys=False))
        return path

    return write


TINY_TRAINING = {
    "name": "tiny",
    "seed": 5,
    "scenario": "keyed_60mm",
    "out": "unused",
    "dataset": {"samples_per_class": 12, "train_per_class": 9},
    "cv_folds": 3,
    "searches": {
        "ga": {"population": 8, "generations": 3, "bits": 8, "patience": 2},
        "pso": {"population": 6, "iterations": 2, "patience": 2},
        "grid": {"C": [10.0, 100.0], "gamma": [1.0, 10.0]},
    },
}


@pytest.fixture(scope="session")
def tiny_models(tmp_path_factory: pytest.TempPathFactory):
    """Dataset and the three classifiers trained on 12 samples per class (about 10 s on 2 cores)."""
    import os

    from pih.learn.config import TrainingSpec
    from pih.learn.train import train_models
    from pih.load import load_spec

    os.environ["PIH_CONFIGS"] = str(REPO / "configs")
    folder = tmp_path_factory.mktemp("tiny_models")
    path = folder / "tiny.yaml"
    path.write_text(yaml.safe_dump(TINY_TRAINING))
    spec = load_spec(path, TrainingSpec)
    progress: list[tuple[str, int, int]] = []
    dataset, models = train_models(spec, out=folder, jobs=2, source=str(path),
                                   progress=lambda *event: progress.append(event))  # fmt: skip
    TRAINING_PROGRESS[:] = progress
    return spec, dataset, {m.result.method: m for m in models}


TRAINING_PROGRESS: list[tuple[str, int, int]] = []  # what the tiny training reported, for its test

SQUARE_START = {  # the square stage's start: on the axis, the key turned off the keyway, a drawn light
    "position": {"kind": "fixed"},
    "deflection": {"kind": "uniform_deflection", "min_deg": 1.0, "max_deg": 90.0},
    "light": {"kind": "choice", "conditions": ["normal", "low", "intense", "relatively_strong", "relatively_low"]},
}
SQUARE_BOARDS = {  # keyway_vision's calibration boards for keyed_60mm_square (as configs/strategies/square_vision_*)
    "end_board": {"centre_mm": [18.4, 18.4, 55.0], "square_mm": 4.0},
    "bottom_board": {"centre_mm": [32.2, 0.0, 20.0], "square_mm": 2.0},
}
TINY_SEGMENTATION = {
    "kind": "segmentation",
    "name": "tiny_segnet",
    "seed": 3,
    "scenario": "keyed_60mm_square",
    "out": "unused",
    "frames": {"train_images": 6, "test_images": 4, "cameras": {"end_camera": "key", "bottom_camera": "aperture"},
               "lights": ["normal", "low", "intense"]},
    "net": {"channels": [4, 8]},
    "training": {"epochs": 1},
}  # fmt: skip


@pytest.fixture(scope="session")
def tiny_segnet(tmp_path_factory: pytest.TempPathFactory):
    """The square stage's segmentation net trained on 6 rendered frames for one epoch (about 15 s on 2 cores);
    None without the vision extra."""
    import importlib.util
    import os

    if any(importlib.util.find_spec(m) is None for m in ("cv2", "jax", "equinox", "optax")):
        return None
    from pih.learn.segmentation import SegmentationTrainingSpec, train_segmentation
    from pih.load import load_spec

    os.environ["PIH_CONFIGS"] = str(REPO / "configs")
    folder = tmp_path_factory.mktemp("tiny_segnet")
    path = folder / "tiny_segnet.yaml"
    path.write_text(yaml.safe_dump(TINY_SEGMENTATION))
    spec = load_spec(path, SegmentationTrainingSpec)
    return spec, train_segmentation(spec, out=folder, source=str(path))


def open_carriage(scenario, *, budget_s: float = 10.0, seed: int = 0, label: str = "test"):
    """A fresh rig and carriage on `scenario` (the path every trial takes), for physics tests."""
    from pih.config import LimitsSpec
    from pih.trial import open_rig

    return open_rig(scenario, limits=LimitsSpec(time_budget_s=budget_s), seed=seed, label=label)


def without_noise(scenario):
    """The scenario with its wrist sensor's noise and zero error switched off (its filter kept), other sensors as
    they are."""
    wrist = scenario.sensors["wrist"]
    quiet = {**wrist.params, "noise_force_n": 0.0, "noise_moment_nm": 0.0, "tare_bias_force_n": 0.0,
             "tare_bias_moment_nm": 0.0}  # fmt: skip
    from pih.config import SensorSpec

    sensors = {**scenario.sensors, "wrist": SensorSpec(kind=wrist.kind, **quiet)}
    return scenario.model_copy(update={"sensors": sensors})


def interruptible() -> None:
    """`preexec_fn` for a subprocess a test will Ctrl-C: SIGINT back to its default, which a background job
    (a CI step started with `&`, `nohup`) would otherwise inherit as ignored."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)


def contract_row(trial: int, strategy: str, **fields):
    """A trial row with every contract field (DESIGN.md section 3) at a plain value, `fields` set over them: what
    a test writes into a trials.jsonl by hand."""
    row = {"trial": trial, "strategy": strategy, "strategy_name": "spiral", "seed": 1000 + trial, "status": "ok",
           "success": False, "time_s": 1.0, "reason": "", "initial_error": {"x_mm": 0.0, "y_mm": 0.0},
           "wall_s": 0.01}  # fmt: skip
    row.update(fields)
    return row


def square_scenario(tmp_path_factory: pytest.TempPathFactory, initial_error: dict | None = None):
    """The shipped square-stage scenario (keyed_60mm_square) as a campaign loads it, for a module's fixtures."""
    from pih.load import load_campaign

    path = tmp_path_factory.mktemp("square") / "square.yaml"
    campaign = small_campaign(scenario="keyed_60mm_square", strategies=["square_blind"],
                              initial_error=initial_error or SQUARE_START, reference=None)  # fmt: skip
    path.write_text(yaml.safe_dump(campaign))
    return load_campaign(path).scenario


def small_campaign_file(tmp_path_factory: pytest.TempPathFactory, trials: int) -> Path:
    """`small_campaign(trials=...)` written to a file of its own, for a module's fixtures."""
    import json
    import os

    os.environ.setdefault("PIH_CONFIGS", str(REPO / "configs"))
    path = tmp_path_factory.mktemp("campaign") / "c.yaml"
    path.write_text(json.dumps(small_campaign(trials=trials)))
    return path


def serial_rows_of(campaign: Path, tmp_path_factory: pytest.TempPathFactory) -> list[dict]:
    """The campaign's rows from a serial run, wall time left out, in (trial, label) order: what every executor's
    rows must equal."""
    from pih.load import load_campaign
    from pih.run.runner import run_campaign
    from pih.store import RunDirectory

    run = RunDirectory(tmp_path_factory.mktemp("serial") / "run")
    rows = run_campaign(load_campaign(campaign), run, jobs=1).rows
    return sorted(
        ({k: v for k, v in r.items() if k != "wall_s"} for r in rows), key=lambda r: (r["trial"], r["strategy"])
    )
