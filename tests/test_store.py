"""Run directory: append-only rows, a cut-short last line, corrupt files, the lock."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pih.errors import InputError
from pih.store import RunDirectory
from tests.conftest import contract_row


def test_rows_round_trip_and_truncated_tail_is_repaired(tmp_path: Path) -> None:
    run = RunDirectory(tmp_path / "run")
    run.path.mkdir()
    run.append(contract_row(0, "a", time_s=0.1 + 0.2))
    run.append(contract_row(1, "a", time_s=1e-300))
    with run.trials_path.open("a") as handle:
        handle.write('{"trial": 2, "strategy": "a \\"fast\\"", "fin')  # a kill in the middle of a write
    rows, cut = run.read_rows()
    assert cut is not None and [r["trial"] for r in rows] == [0, 1]
    assert (cut.line, cut.trial, cut.strategy) == (3, 2, 'a "fast"')
    assert cut.describe() == "line 3, trial 2 of 'a \"fast\"'"
    assert rows[0]["time_s"] == 0.1 + 0.2  # floats survive bit for bit
    rows, cut = run.read_rows(repair=True)
    assert cut is not None
    assert run.read_rows() == (rows, None)
    assert run.trials_path.read_text().count("\n") == 2


def test_rows_start_with_trial_and_strategy(tmp_path: Path) -> None:
    run = RunDirectory(tmp_path)
    run.append({"wall_s": 1.0, "success": True, "strategy": "s", "trial": 7})
    assert run.trials_path.read_text().startswith('{"trial": 7, "strategy": "s", "success": true')


def test_artifacts_go_to_their_folder_and_nowhere_else(tmp_path: Path) -> None:
    from pih.store import Artifact

    run = RunDirectory(tmp_path)
    assert run.write_artifact(Artifact("traces", "trial-0-a.csv", b"t_s\n0\n")) == tmp_path / "traces" / "trial-0-a.csv"
    with pytest.raises(ValueError, match="not a file name"):
        run.write_artifact(Artifact("traces", "../manifest.json", b"{}"))


def test_corrupt_middle_line_is_an_input_error_and_nothing_changes(tmp_path: Path) -> None:
    run = RunDirectory(tmp_path)
    good = [json.dumps(contract_row(i, "a")) for i in (0, 1)]
    run.trials_path.write_text(f"{good[0]}\nnot json\n{good[1]}\n")
    before = run.trials_path.read_bytes()
    with pytest.raises(InputError, match=r"trials.jsonl:2: corrupt trial row.*delete line 2 \(sed -i '2d' .*--resume"):
        run.read_rows(repair=True)
    assert run.trials_path.read_bytes() == before


def test_manifest_errors(tmp_path: Path) -> None:
    run = RunDirectory(tmp_path)
    with pytest.raises(InputError, match="not a run directory"):
        run.read_manifest()
    run.manifest_path.write_text("{broken")
    with pytest.raises(InputError, match="corrupt manifest"):
        run.read_manifest()


def test_lock_refuses_a_second_writer(tmp_path: Path) -> None:
    run = RunDirectory(tmp_path / "run")
    with (
        run.lock(),
        pytest.raises(InputError, match="another pih run is writing"),
        RunDirectory(run.path).lock(),
    ):
        pass
    with run.lock():  # released after the first holder leaves
        pass
