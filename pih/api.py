"""pih from Python (a notebook, a script): run a campaign or open a run directory, and get its rows as frames.

```python
from pih import api

run = api.run("quickstart", trials=2)   # what `pih run campaign quickstart --trials 2` does, printing nothing
run.trials                               # one line per trial row (trials.csv)
run.summary                              # one line per strategy (summary.csv)
api.load("results/car_vertical/20261214-101500-1a2b3c4d").nested("attempts")   # a CaR run's attempts, one line each
```

`run` goes through the machinery `pih run campaign` uses (`prepare_run`, which that command calls too, then
`pih.run.runner.run_campaign` and `pih.report.build.build_report`), so the run directory it writes is the one the
command would write. Bad input raises the one-line `pih.errors.InputError` the command prints before exiting 2,
and nothing is written; a lost cluster raises `ExecutorFailed` (the command's exit 1), a replay that differs
`CheckFailed`. Nothing is printed, except the progress bar (on stderr) when asked; what a resume repaired (a last
line a kill cut short) is a RuntimeWarning, where the command prints a warning. docs/api.md has the examples.
"""

from __future__ import annotations

import functools
import json
import tempfile
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

from pih.errors import CheckFailed, ExecutorFailed, InputError
from pih.store import RunDirectory

if TYPE_CHECKING:
    import pandas as pd

    from pih.config import CampaignSpec
    from pih.trial import TrialTask

__all__ = ["Run", "load", "prepare_run", "run"]


class PreparedRun(NamedTuple):
    """What a run needs before its first trial: the loaded campaign, its run directory, and for a new run the
    manifest and scene XML to write (None for both on a resume, which reads the run's own)."""

    spec: CampaignSpec
    run_dir: RunDirectory
    manifest: dict[str, Any] | None
    scene_xml: str | None


def prepare_run(
    path: Path,
    *,
    trials: int | None = None,
    seed: int | None = None,
    out: Path | None = None,
    resume: bool = False,
    strategies: list[str] | None = None,
    configs: Path | None = None,
    models: Path | None = None,
) -> PreparedRun:
    """Load and check the campaign file `path` (every plugin check; `trials`, `seed`: overrides), check the
    `strategies` named (labels, names or variants; None: all), name the run directory (`out`, else
    results/<campaign>/<time>-<hash> under the current directory) and, unless `resume`, make the new run's
    manifest and scene XML. Shared by `pih run campaign` and `run`; writes nothing."""
    from pih.cli.launch import default_run_dir, new_run_files
    from pih.load import load_campaign
    from pih.run.plan import select_strategies

    spec = load_campaign(path, trials=trials, seed=seed, configs=configs, models=models)
    selected = select_strategies(spec, strategies)
    run_dir = RunDirectory(out or default_run_dir(spec))
    if resume:
        return PreparedRun(spec, run_dir, None, None)
    manifest, scene_xml = new_run_files(
        spec, path, configs=configs, models=models, selected=selected if strategies else None
    )
    return PreparedRun(spec, run_dir, manifest, scene_xml)


@dataclass(eq=False)
class Run:
    """One run directory as read when it was opened (`load` again to see rows appended since).

    `path` is the directory (absolute), `manifest` its manifest.json, `rows` its trial rows as trials.jsonl holds
    them (a last line cut short by a kill left out). The frames are made on first use.
    """

    path: Path
    manifest: dict[str, Any] = field(repr=False)
    rows: list[dict[str, Any]] = field(repr=False)

    def __repr__(self) -> str:
        return f"Run({str(self.path)!r}: campaign {self.name!r}, {len(self.rows)} rows, {self.status})"

    @property
    def name(self) -> str:
        """The campaign's name."""
        return str(self.manifest["campaign"]["name"])

    @property
    def status(self) -> str:
        """`complete`, `running` or `interrupted` (`--resume`, or `run(..., resume=True)`, finishes it)."""
        return str(self.manifest.get("status", "unknown"))

    @functools.cached_property
    def trials(self) -> pd.DataFrame:
        """One line per trial row, sorted by trial then strategy: what trials.csv holds
        (`pih.report.flat.flat_trials`; the lists of records are in `nested`)."""
        from pih.report.flat import flat_trials

        return flat_trials(self.rows)

    @property
    def nested_fields(self) -> list[str]:
        """The row fields that are lists of records (CaR's `attempts`), each a frame of its own in `nested`."""
        from pih.report.flat import nested_fields

        return nested_fields(self.rows)

    def nested(self, field: str) -> pd.DataFrame:
        """A list-of-records field (`attempts`) as a frame: one line per record, its row's trial, strategy (and
        variant) in front, then `record` (its position in the row's list), then its fields: what
        trials-<field>.csv holds. An InputError names the nested fields when `field` is not one."""
        from pih.report.flat import nested_records

        return nested_records(self.rows, field)

    @functools.cached_property
    def summary(self) -> pd.DataFrame:
        """One line per strategy (trials, successes, success rate with its Wilson interval, times, the paper's
        values where the campaign names them): what summary.csv holds (`pih.report.summary.summarise`)."""
        from pih.report.summary import summarise
        from pih.report.view import RunView

        return summarise(RunView(self.manifest, self.rows))

    def report(self, *, latex: bool = False) -> Path:
        """Write the report (summary.csv, trials.csv, report.md, figures; with `latex`, tables/*.tex) into the run
        directory, as `pih report RUN_DIR` does, and return the path of report.md."""
        from pih.report.build import build_report

        build_report(RunDirectory(self.path), latex=latex)
        return self.path / "report.md"

    def replay(self, trial: int, strategy: str) -> dict[str, Any]:
        """Run trial `trial` of the arm `strategy` (its label, or its strategy's name or variant where that names one
        arm) again from the manifest, as `pih run trial` does, and return the new row; CheckFailed when it differs
        from the recorded row in any field but wall_s."""
        from pih.rows import differing_fields
        from pih.trial import run_trial

        task = _replay_task(self, trial, strategy)
        row = run_trial(task, trace=False).row
        recorded = [r for r in self.rows if r["trial"] == trial and r["strategy"] == task.strategy.label]
        differences = differing_fields(recorded[0], row) if recorded else []
        if differences:
            raise CheckFailed(f"replay differs from the recorded row in: {', '.join(differences)}")
        return row


def load(run_dir: str | Path) -> Run:
    """The run directory `run_dir` (written by `pih run campaign`, `pih check` or `run`): InputError when it is not
    one, or its manifest or trials.jsonl is corrupt."""
    directory = RunDirectory(Path(run_dir))
    manifest = directory.read_manifest()
    rows, _ = directory.read_rows()
    return Run(directory.path.resolve(), manifest, rows)


def run(
    campaign: str | Path | Mapping[str, Any],
    *,
    trials: int | None = None,
    seed: int | None = None,
    jobs: int = 1,
    executor: str | None = None,
    address: str | None = None,
    out: str | Path | None = None,
    resume: bool = False,
    strategy: str | Sequence[str] | None = None,
    configs: str | Path | None = None,
    models: str | Path | None = None,
    report: bool = True,
    progress: bool = False,
) -> Run:
    """Run a campaign and return its run; what `pih run campaign` does, printing nothing.

    `campaign` is a campaign file, a shipped campaign's name (`"quickstart"`), or the campaign itself as a mapping
    (what its YAML would hold; its fragments resolve in `configs`, `$PIH_CONFIGS`, the project of the current
    directory, else the shipped one; the manifest then names no campaign file). `trials` and `seed` override the
    campaign's. `jobs` worker processes (0: all cores; 1, the default, runs in this process); `executor` names
    one (serial, process, dask; default: serial for one job, process otherwise) and `address` a running Dask
    cluster's scheduler. `out` is the run directory (default: results/<campaign>/<time>-<hash> under the current
    directory); `resume` finishes the run there. `strategy`: only these arms (labels, strategy names or
    variants). `configs`, `models`: the folders `--configs` and `--models` name. `report`: write summary.csv,
    trials.csv, report.md and the figures when the trials are done, as the command does. `progress`: show the
    command's progress bar on stderr.

    Ctrl-C raises `pih.run.runner.CampaignInterrupted` saying how to resume; the rows so far are on disk.
    """
    from pih.config.project import find_campaign

    _check_options(trials=trials, seed=seed, jobs=jobs, resume=resume, out=out, executor=executor, address=address)
    strategies = [strategy] if isinstance(strategy, str) else list(strategy) if strategy is not None else None
    configs_path = Path(configs) if configs is not None else None
    models_path = Path(models) if models is not None else None
    out_path = Path(out) if out is not None else None
    with tempfile.TemporaryDirectory(prefix="pih-api-") as scratch:
        if isinstance(campaign, Mapping):
            path, configs_path = _campaign_file(campaign, Path(scratch), configs_path)
        elif isinstance(campaign, str | Path):
            path = find_campaign(Path(campaign), configs=configs_path)
        else:
            raise InputError(f"campaign {campaign!r}: expected a file, a shipped campaign's name or a mapping")
        prepared = prepare_run(path, trials=trials, seed=seed, out=out_path, resume=resume, strategies=strategies,
                               configs=configs_path, models=models_path)  # fmt: skip
    if prepared.manifest is not None and isinstance(campaign, Mapping):
        prepared.manifest["campaign_file"] = None  # the temporary file is gone
    _run_trials(prepared, jobs=jobs, executor=executor, address=address, strategies=strategies, resume=resume,
                progress=progress)  # fmt: skip
    if report:
        from pih.report.build import build_report

        build_report(prepared.run_dir)
    return load(prepared.run_dir.path)


# ---------------------------------------------------------------------------------------------------- internals


def _check_options(
    *, trials: int | None, seed: int | None, jobs: int, resume: bool, out: object, executor: str | None,
    address: str | None,
) -> None:  # fmt: skip
    """What the command's option types check (`--trials` at least 1, ...), with the same kind of message."""
    for name, value, low in (("trials", trials, 1), ("seed", seed, 0), ("jobs", jobs, 0)):
        if value is None and name != "jobs":
            continue
        if not isinstance(value, int) or isinstance(value, bool) or value < low:
            raise InputError(f"{name}={value!r}: expected an integer of at least {low}")
    if resume and out is None:
        raise InputError("resume=True needs out=RUN_DIR: the run directory to finish")
    if address is not None and executor is None:
        raise InputError(f"address={address!r}: names a cluster's scheduler; it needs executor='dask'")


def _campaign_file(campaign: Mapping[str, Any], scratch: Path, configs: Path | None) -> tuple[Path, Path]:
    """A campaign given as a mapping, written as YAML into `scratch`, and the configs folder its fragments resolve
    in (the given one, else $PIH_CONFIGS, the project of the current directory, or the shipped one)."""
    import yaml

    from pih.config.project import find_project
    from pih.rows import label_slug

    try:
        text = yaml.safe_dump(json.loads(json.dumps(dict(campaign))), sort_keys=False, allow_unicode=True)
    except (TypeError, ValueError) as exc:
        raise InputError(f"campaign mapping: not plain data a YAML file can hold ({exc})") from None
    name = campaign.get("name")
    path = scratch / f"{label_slug(name) if isinstance(name, str) and label_slug(name) else 'campaign'}.yaml"
    path.write_text(text)
    return path, find_project(Path.cwd(), configs=configs).configs


def _run_trials(
    prepared: PreparedRun, *, jobs: int, executor: str | None, address: str | None, strategies: list[str] | None,
    resume: bool, progress: bool,
) -> None:  # fmt: skip
    from pih.run.executors import default_jobs
    from pih.run.runner import CampaignInterrupted, run_campaign

    bar = None
    if progress:
        from pih.cli.progress import TrialProgress

        bar = TrialProgress(prepared.spec.name)
    try:
        run_campaign(
            prepared.spec,
            prepared.run_dir,
            jobs=jobs or default_jobs(),
            executor=executor,
            executor_options={"address": address} if address is not None else None,
            strategies=strategies,
            resume=resume,
            manifest=prepared.manifest,
            scene_xml=prepared.scene_xml,
            on_start=bar.on_start if bar else None,
            on_row=bar.on_row if bar else None,
            on_notice=lambda message: warnings.warn(message, RuntimeWarning, stacklevel=2),
        )
    except (CampaignInterrupted, ExecutorFailed) as exc:
        if isinstance(exc, ExecutorFailed) and not exc.resumable:
            raise
        again = f"finish it with pih.api.run(..., out={str(prepared.run_dir.path)!r}, resume=True)"
        raise type(exc)(f"{exc}. {again}") from None
    finally:
        if bar is not None:
            bar.stop()


def _replay_task(run: Run, index: int, strategy: str) -> TrialTask:
    """The task of one recorded trial, as `pih run trial` plans it: from the manifest, that trial alone drawn."""
    from pih.load import campaign_from_manifest
    from pih.run.plan import plan

    spec = campaign_from_manifest(run.manifest, source=str(run.path / "manifest.json"))
    if not isinstance(index, int) or isinstance(index, bool) or not 0 <= index < spec.trials:
        raise InputError(f"trial={index!r}: the campaign has trials 0..{spec.trials - 1}")
    chosen = plan(spec, strategies=[strategy])
    tasks = chosen.trial_tasks(index)
    if len(tasks) > 1:
        labels = ", ".join(repr(t.strategy.label) for t in tasks)
        raise InputError(f"strategy={strategy!r} names {len(tasks)} arms of this run; give one label: {labels}")
    return tasks[0]
