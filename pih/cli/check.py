"""`pih check`: run a campaign (or read a finished run) and hold it to the campaign's `expect:` block.

`pih check CAMPAIGN` runs it and checks it; `pih check RUN_DIR` checks a finished run; `pih check FOLDER`
checks every campaign in a folder (all are validated before any runs). `pih check --bless RUN_DIR` writes the
`expect:` block from a reference run. Exit 0 when every expectation holds, 1 with a table of what fell
outside, 2 for bad input (nothing written).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from pih.cli.common import (
    AddressOption,
    ConfigsOption,
    ExecutorOption,
    JobsOption,
    ModelsOption,
    exit_codes,
    stderr,
    stdout,
)

if TYPE_CHECKING:
    from pih.config import CampaignSpec
    from pih.report.expectations import CheckResult
    from pih.rows import Row
    from pih.store import RunDirectory


@dataclass
class Target:
    """One campaign to check: its file, its spec, and the run that answers (None: run it now, into `out`)."""

    path: Path
    spec: CampaignSpec
    run_dir: RunDirectory | None
    out: Path | None = None
    configs: Path | None = None
    models: Path | None = None


@exit_codes
def check(
    target: Annotated[
        Path, typer.Argument(metavar="TARGET", help="A campaign file (or shipped name), a run directory, or a folder.")
    ],
    bless: Annotated[
        bool, typer.Option("--bless", help="Write the campaign's expect: block from the run directory TARGET.")
    ] = False,
    campaign: Annotated[
        Path | None,
        typer.Option(metavar="FILE", help="The campaign file a run directory is checked against (default: its own)."),
    ] = None,
    junit: Annotated[Path | None, typer.Option(metavar="FILE", help="Also write the results as JUnit XML.")] = None,
    jobs: JobsOption = 0,
    executor: ExecutorOption = None,
    address: AddressOption = None,
    out: Annotated[
        Path | None,
        typer.Option(metavar="DIR", help="Run directory (for a folder: one per campaign inside it)."),
    ] = None,
    configs: ConfigsOption = None,
    models: ModelsOption = None,
) -> None:
    """Check a campaign's run against its expect: block (bands and paired comparisons; exact rows when the code,
    seed and libraries are the blessed reference's).

    Exit 0 when every expectation holds, 1 when one falls outside (a table says which), 2 for bad input.

    \b
    Examples:
    pih check campaigns/regression/ --junit check.xml
    pih check results/quickstart/20261214-101500-1a2b3c4d
    pih check --bless results/regression_spiral/20261215-093000-1a2b3c4d
    """
    from pih.errors import CheckFailed, InputError

    if bless:
        if out is not None or junit is not None:
            raise InputError("--bless writes the campaign's expect: block; --out and --junit do not apply to it")
        bless_run(target, campaign=campaign, configs=configs, models=models)
        return
    if address is not None and executor is None:
        raise InputError(f"--address {address}: names a cluster's scheduler; it needs --executor dask")
    targets = resolve_targets(target, campaign=campaign, out=out, configs=configs, models=models)
    from pih.run.executors import EXECUTORS, default_jobs

    if executor is not None:
        EXECUTORS.get(executor)
    options = {"address": address} if address is not None else None
    results: list[CheckResult] = []
    run_dirs = []
    for item in targets:
        run_dir = item.run_dir or run_target(item, jobs=jobs or default_jobs(), executor=executor, options=options,
                                             configs=configs, models=models)  # fmt: skip
        found, mode = judge(item, run_dir)
        print_results(item.spec.name, mode, found)
        blessed = item.spec.expect.blessed if item.spec.expect else None
        reference = Path(blessed.run) if blessed else None
        if (
            reference
            and reference.is_dir()
            and reference.resolve() != run_dir.path.resolve()
            and not all(r.passed for r in found)
        ):
            stdout.print(f"  what changed, trial by trial: pih compare {reference} {run_dir.path}")
        results += found
        run_dirs.append(run_dir.path)
    if junit is not None:
        from pih.config.editing import write_atomically
        from pih.report.junit import junit_xml

        junit.parent.mkdir(parents=True, exist_ok=True)
        write_atomically(junit, junit_xml(results))
        stderr.print(f"JUnit XML: {junit}")
    for path in run_dirs:
        typer.echo(str(path))
    failed = [r for r in results if not r.passed]
    if failed:
        raise CheckFailed(f"{len(failed)} of {len(results)} expectations fell outside (table above)")


def resolve_targets(
    target: Path, *, campaign: Path | None, out: Path | None, configs: Path | None, models: Path | None
) -> list[Target]:
    """What TARGET names, every campaign loaded and validated (with an `expect:` block) before anything runs."""
    from pih.config.project import find_campaign
    from pih.errors import InputError
    from pih.store import MANIFEST, RunDirectory

    if target.is_dir() and (target / MANIFEST).exists():
        directory = RunDirectory(target)
        path = campaign_file_of(directory, campaign)
        return [Target(path, load_expecting(path, configs=configs, models=models), directory, None, configs, models)]
    if campaign is not None:
        raise InputError(f"--campaign {campaign}: only for checking a run directory; {target} is not one")
    if target.is_dir():
        files = sorted(p for p in target.iterdir() if p.suffix in (".yaml", ".yml") and p.is_file())
        if not files:
            raise InputError(f"{target}: no campaign files (*.yaml) in this folder, and no {MANIFEST}")
        specs = [load_expecting(p, configs=configs, models=models) for p in files]
        names = [s.name for s in specs]
        if len(set(names)) != len(names):
            raise InputError(f"{target}: two campaigns share a name ({', '.join(sorted(names))})")
        targets = [
            Target(p, s, None, out / s.name if out else None, configs, models)
            for p, s in zip(files, specs, strict=True)
        ]
        for item in targets:
            refuse_used(item.out)
        return targets
    path = find_campaign(target, configs=configs)
    refuse_used(out)
    return [Target(path, load_expecting(path, configs=configs, models=models), None, out, configs, models)]


def refuse_used(out: Path | None) -> None:
    """A run directory to be written must be new: refused before any campaign runs."""
    from pih.errors import InputError

    if out is not None and out.exists() and any(out.iterdir()):
        raise InputError(f"{out}: already holds files; check that run with pih check {out}, or give another --out")


def load_expecting(path: Path, *, configs: Path | None, models: Path | None) -> CampaignSpec:
    """The campaign at `path`, refused (exit 2) when it has no `expect:` block to check against."""
    from pih.errors import InputError
    from pih.load import load_campaign

    spec = load_campaign(path, configs=configs, models=models)
    if spec.expect is None or (not spec.expect.count() and spec.expect.blessed is None):
        raise InputError(
            f"{path}: no expect: block to check against; run the campaign and bless it: "
            f"pih run campaign {path} --out RUN_DIR, then pih check --bless RUN_DIR"
        )
    if spec.expect.blessed is not None and not (path.parent / spec.expect.blessed.rows).is_file():
        raise InputError(
            f"{path}: expect.blessed.rows names {spec.expect.blessed.rows!r}, which is not beside it; "
            "bless the campaign again"
        )
    return spec


def campaign_file_of(directory: RunDirectory, campaign: Path | None) -> Path:
    """The campaign file whose expectations apply to a run: --campaign, else the one the run was made from."""
    from pih.errors import InputError

    if campaign is not None:
        if not campaign.is_file():
            raise InputError(f"--campaign {campaign}: no such file")
        return campaign
    named = directory.read_manifest().get("campaign_file")
    if not named or not Path(named).is_file():
        raise InputError(
            f"{directory.path}: its campaign file {named!r} is not here (it is named as the run saw it); "
            "name it with --campaign FILE"
        )
    return Path(named)


def run_target(
    item: Target,
    *,
    jobs: int,
    executor: str | None,
    options: dict[str, str] | None,
    configs: Path | None,
    models: Path | None,
) -> RunDirectory:
    """Run the campaign into a new run directory, with the progress bar `pih run campaign` shows."""
    from pih.cli.launch import default_run_dir, new_run_files
    from pih.cli.progress import TrialProgress
    from pih.errors import ExecutorFailed
    from pih.run.runner import CampaignInterrupted, run_campaign
    from pih.store import RunDirectory

    run_dir = RunDirectory(item.out or default_run_dir(item.spec))
    manifest, scene_xml = new_run_files(item.spec, item.path, configs=configs, models=models)
    progress = TrialProgress(item.spec.name)
    try:
        run_campaign(item.spec, run_dir, jobs=jobs, executor=executor, executor_options=options, manifest=manifest,
                     scene_xml=scene_xml, on_start=progress.on_start, on_row=progress.on_row)  # fmt: skip
    except (CampaignInterrupted, ExecutorFailed) as exc:
        progress.stop()
        where = "".join(f" --{k} {v}" for k, v in [("executor", executor), *(options or {}).items()] if v)
        again = (f"Finish it with:\n  pih run campaign {item.path} --out {run_dir.path} --resume{where}\n"
                 f"then check it with:\n  pih check {run_dir.path}")  # fmt: skip
        if isinstance(exc, ExecutorFailed):
            raise ExecutorFailed(f"{exc}. {again}") from None
        typer.echo(f"interrupted: {exc}. {again}", err=True)
        raise typer.Exit(130) from None
    finally:
        progress.stop()
    return run_dir


def judge(item: Target, run_dir: RunDirectory) -> tuple[list[CheckResult], str]:
    """The run's results against the campaign's expectations, and which mode decided (exact or bands)."""
    from pih.report.expectations import check_run, exact_mode_blocker, exact_result
    from pih.report.view import RunView

    manifest, rows = finished_run(run_dir, item.path)
    refuse_other_campaign(item, manifest, run_dir)
    expect = item.spec.expect
    assert expect is not None
    results = check_run(RunView(manifest, rows), expect)
    if expect.blessed is None:
        return results, "bands (no blessed reference)"
    blocker = exact_mode_blocker(manifest, expect.blessed)
    if blocker is not None:
        return results, f"bands ({blocker})"
    reference = read_reference_rows(item.path.parent / expect.blessed.rows)
    return [exact_result(item.spec.name, rows, reference), *results], "exact (code, seed and libraries as blessed)"


def finished_run(run_dir: RunDirectory, campaign: Path) -> tuple[dict, list[Row]]:
    """The manifest and rows of a run that finished; one still running, interrupted or cut short is bad input
    naming the command that finishes it."""
    from pih.errors import InputError

    manifest = run_dir.read_manifest()
    rows, cut = run_dir.read_rows()
    if cut is not None or manifest.get("status") != "complete":
        raise InputError(
            f"{run_dir.path}: the run is not finished (status {manifest.get('status')!r}); finish it with "
            f"pih run campaign {campaign} --out {run_dir.path} --resume"
        )
    return manifest, rows


def refuse_other_campaign(item: Target, manifest: dict, run_dir: RunDirectory, *, same_seed: bool = False) -> None:
    """A run is checked only against the campaign it ran (any seed, unless `same_seed`; its size must match,
    since the bands are for a rerun of the same size): InputError listing what differs."""
    from pih.errors import InputError
    from pih.load import project_of
    from pih.report.expectations import portable_campaign
    from pih.run.runner import changed_keys

    ours = portable_campaign(manifest.get("campaign", {}), (manifest.get("paths") or {}).get("models"))
    project = project_of(item.path, configs=item.configs, models=item.models)
    theirs = portable_campaign(item.spec.model_dump(mode="json"), str(project.models))
    if not same_seed:
        ours, theirs = ({k: v for k, v in c.items() if k != "seed"} for c in (ours, theirs))
    changes = changed_keys(ours, theirs)
    if changes:
        shown = "; ".join(changes[:6]) + (f"; and {len(changes) - 6} more" if len(changes) > 6 else "")
        raise InputError(f"{run_dir.path}: ran another campaign than {item.path} ({shown})")
    if manifest.get("selected"):
        raise InputError(f"{run_dir.path}: ran only some arms (--strategy {', '.join(manifest['selected'])})")


def read_reference_rows(path: Path) -> list[Row]:
    """The blessed reference rows (JSON lines); a missing or corrupt file is bad input naming the line."""
    from pih.errors import InputError

    if not path.is_file():
        raise InputError(f"{path}: the blessed reference rows are missing; bless the campaign again")
    rows = []
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError as exc:
            raise InputError(f"{path}:{number}: corrupt reference row ({exc}); bless the campaign again") from None
        if not isinstance(row, dict) or not {"trial", "strategy"} <= row.keys():
            raise InputError(f"{path}:{number}: a reference row needs 'trial' and 'strategy'")
        rows.append(row)
    return rows


def print_results(name: str, mode: str, results: list[CheckResult]) -> None:
    """One campaign's expectations as a table, then what fell outside with the reason."""
    from rich.table import Table
    from rich.text import Text

    table = Table(title=f"{name}: {mode}", title_justify="left")
    for column in ("check", "value", "expected", "result"):
        table.add_column(column, overflow="fold")
    for r in results:
        table.add_row(Text(r.name), Text(r.value), Text(r.expected), Text("pass" if r.passed else "FAIL"))
    stdout.print(table)
    for r in results:
        if not r.passed:
            detail = f". {r.detail}" if r.detail else ""
            stdout.print(Text(f"  FAIL {r.name}: {r.value}; expected {r.expected}{detail}"))


def bless_run(target: Path, *, campaign: Path | None, configs: Path | None, models: Path | None) -> None:
    """Write the campaign's `expect:` block (and its reference rows beside it) from the finished run `target`."""
    import os

    from pih.config.editing import with_expect_block, write_atomically
    from pih.config.expect import ExpectSpec
    from pih.errors import InputError
    from pih.load import load_campaign
    from pih.report.bless import blessed_expect
    from pih.report.expectations import check_run, reference_rows_text
    from pih.report.view import RunView
    from pih.store import MANIFEST, RunDirectory

    if not (target / MANIFEST).is_file():
        raise InputError(f"--bless {target}: not a run directory (no {MANIFEST}); bless a finished run")
    directory = RunDirectory(target)
    path = campaign_file_of(directory, campaign)
    spec = load_campaign(path, configs=configs, models=models)
    item = Target(path, spec, directory, None, configs, models)
    manifest, rows = finished_run(directory, path)
    refuse_other_campaign(item, manifest, directory, same_seed=True)
    expected = spec.trials * len(spec.arms())
    if len(rows) != expected:
        raise InputError(f"--bless {target}: {len(rows)} rows, the campaign makes {expected}")
    rows_file = f"{path.stem}.reference.jsonl"
    comparisons = list(spec.expect.comparisons) if spec.expect else []
    block = blessed_expect(RunView(manifest, rows), run=str(directory.path), rows_file=rows_file,
                           comparisons=comparisons)  # fmt: skip
    expect = ExpectSpec.model_validate(block)
    text = with_expect_block(path.read_text(), block)
    trial_file = path.with_name(f".{path.stem}.blessing.yaml")
    try:
        trial_file.write_text(text)
        load_campaign(trial_file, configs=configs, models=models)  # the written file must load as it stands
        write_atomically(path.with_name(rows_file), reference_rows_text(rows))
        os.replace(trial_file, path)
    finally:
        trial_file.unlink(missing_ok=True)
    results = check_run(RunView(manifest, rows), expect)
    print_results(spec.name, "blessed from this run", results)
    stderr.print(f"wrote {path} (expect: {expect.count()} checks) and {path.with_name(rows_file)}")
    failed = [r.name for r in results if not r.passed]
    if failed:
        stderr.print(
            f"warning: the reference run itself fails: {'; '.join(failed)}. Checks of this campaign will "
            "fail the same way until the claim or the strategy changes"
        )
    typer.echo(str(path))
