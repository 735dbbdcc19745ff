"""`pih check`: run a campaign (or read a finished run) and hold it to the campaign's `expect:` block.

`pih check CAMPAIGN` runs it (writing the run's report beside its rows) and checks it; `pih check RUN_DIR`
checks a finished run; `pih check FOLDER` checks every campaign in a folder (all are validated before any runs;
dot-files are skipped). `pih check --bless RUN_DIR` writes the `expect:` block from a reference run, and its
rows beside the campaign: the rows file first, then the campaign naming it by its SHA-256, each in one atomic
step, so a kill leaves the old pair or a mismatch that `pih check` refuses (exit 2) until the campaign is
blessed again. Exit 0 when every expectation holds, 1 with a table of what fell outside, 2 for bad input
(nothing written).
"""

from __future__ import annotations

import os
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
    TrustPicklesOption,
    exit_codes,
    stderr,
    stdout,
    trust_pickles,
)

if TYPE_CHECKING:
    from pih.config import CampaignSpec
    from pih.report.expectations import CheckResult
    from pih.rows import Row
    from pih.store import RunDirectory


@dataclass
class Target:
    """One campaign to check: its file, its spec, and the run that answers (None: run it now, into `out`), and
    its blessed reference rows (None: not blessed)."""

    path: Path
    spec: CampaignSpec
    run_dir: RunDirectory | None
    out: Path | None = None
    configs: Path | None = None
    models: Path | None = None
    reference: list[Row] | None = None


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
    pickles: TrustPicklesOption = False,
) -> None:
    """Check a campaign's run against its expect: block: bands and comparisons; exact rows when the code, seed,
    libraries and machine floating point are the blessed reference's, else paired tests against its rows.

    Exit 0 when every expectation holds, 1 when one falls outside (a table says which), 2 for bad input.
    The verdicts are kept in the run directory (check.json) and its report (summary.csv, report.md, figures,
    report.html with the verdicts) is written there, for a campaign that ran here and a run directory alike.

    \b
    Examples (from the repository root, in this order):
    pih check campaigns/regression/ --out results/ci --junit check.xml
    pih check results/ci/regression_layered
    pih check --bless results/ci/regression_layered
    """
    from pih.errors import CheckFailed, InputError

    trust_pickles(pickles)  # before any campaign's models are checked and any worker starts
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
        run_dir = item.run_dir
        made = run_dir is None
        if run_dir is None:
            run_dir = run_target(item, jobs=jobs or default_jobs(), executor=executor, options=options,
                                 configs=configs, models=models)  # fmt: skip
        stored = False
        try:
            found, mode = judge(item, run_dir)
            stored = store_verdicts(run_dir, item.path, mode, found)
        finally:  # a run made here gets its report even if judging it failed; with the verdicts where stored
            if made or stored:
                write_report(run_dir)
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
    from pih.config.project import campaign_files, find_campaign
    from pih.errors import InputError
    from pih.store import MANIFEST, RunDirectory

    if target.is_dir() and (target / MANIFEST).exists():
        directory = RunDirectory(target)
        path = campaign_file_of(directory, campaign)
        spec = load_expecting(path, configs=configs, models=models)
        return [Target(path, spec, directory, None, configs, models, reference_of(path, spec))]
    if campaign is not None:
        raise InputError(f"--campaign {campaign}: only for checking a run directory; {target} is not one")
    if target.is_dir():
        files = campaign_files(target)
        if not files:
            raise InputError(f"{target}: no campaign files (*.yaml) in this folder, and no {MANIFEST}")
        specs = [load_expecting(p, configs=configs, models=models) for p in files]
        names = [s.name for s in specs]
        if len(set(names)) != len(names):
            raise InputError(f"{target}: two campaigns share a name ({', '.join(sorted(names))})")
        targets = [
            Target(p, s, None, out / s.name if out else None, configs, models, reference_of(p, s))
            for p, s in zip(files, specs, strict=True)
        ]
        for item in targets:
            refuse_used(item.out)
        return targets
    path = find_campaign(target, configs=configs)
    refuse_used(out)
    spec = load_expecting(path, configs=configs, models=models)
    return [Target(path, spec, None, out, configs, models, reference_of(path, spec))]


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
            f"{path}: expect.blessed.rows names {spec.expect.blessed.rows!r}, which is not beside it; {BLESS_AGAIN}"
        )
    return spec


BLESS_AGAIN = "bless the campaign again: pih check --bless RUN_DIR"


def reference_of(path: Path, spec: CampaignSpec) -> list[Row] | None:
    """The blessed reference rows of the campaign at `path` (None when it is not blessed), read before anything
    runs: a file whose SHA-256 is not the one `blessed:` records, or that is empty, cut short or corrupt, is bad
    input (exit 2) saying to bless again."""
    from pih.errors import InputError

    blessed = spec.expect.blessed if spec.expect else None
    if blessed is None:
        return None
    rows_path = path.parent / blessed.rows
    rows = read_reference_rows(rows_path)
    if blessed.rows_sha256 is None:
        raise InputError(
            f"{path}: expect.blessed records no rows_sha256 for {rows_path.name} (blessed before pih recorded it), "
            f"so its reference rows cannot be told from another blessing's; {BLESS_AGAIN}"
        )
    from pih.report.expectations import rows_sha256

    digest = rows_sha256(rows_path.read_bytes())
    if digest != blessed.rows_sha256:
        raise InputError(
            f"{rows_path}: its SHA-256 {digest[:12]}… differs from the {blessed.rows_sha256[:12]}… that {path}'s "
            f"expect.blessed records: the pair is not one blessing (a bless cut short, or one file edited by "
            f"hand); {BLESS_AGAIN}"
        )
    return rows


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
        if isinstance(exc, ExecutorFailed) and not exc.resumable:  # it never started: nothing to resume
            raise
        if isinstance(exc, ExecutorFailed):
            raise ExecutorFailed(f"{exc}. {again}") from None
        typer.echo(f"interrupted: {exc}. {again}", err=True)
        raise typer.Exit(130) from None
    finally:
        progress.stop()
    return run_dir


EXACT_MODE = "exact (code, seed, libraries and machine floating point as blessed)"


def judge(item: Target, run_dir: RunDirectory) -> tuple[list[CheckResult], str]:
    """The run's results against the campaign's expectations, and which mode decided: exact (the reference's
    rows field for field), or bands with paired tests against the reference rows, or bands alone."""
    from pih.report.expectations import check_run, exact_mode_blocker, exact_result, reference_paired_results
    from pih.report.view import RunView

    manifest, rows = finished_run(run_dir, item.path)
    refuse_other_campaign(item, manifest, run_dir)
    expect = item.spec.expect
    assert expect is not None
    reference = item.reference
    if expect.blessed is None or reference is None:
        return check_run(RunView(manifest, rows), expect), "bands (no blessed reference)"
    results = check_run(RunView(manifest, rows), expect, reference=RunView(manifest, reference))
    blocker = exact_mode_blocker(manifest, expect.blessed)
    if blocker is None:
        return [exact_result(item.spec.name, rows, reference), *results], EXACT_MODE
    paired = reference_paired_results(item.spec.name, rows, reference, expect, confidence=expect.blessed.confidence)
    return [*results, *paired], f"bands and paired tests: {blocker}"


def write_report(run_dir: RunDirectory) -> None:
    """The report `pih report RUN_DIR` writes (summary.csv, report.md, figures, report.html), into a run `pih check`
    made or judged: after the verdicts are stored, so report.html shows them."""
    from pih.report.build import build_report

    built = build_report(run_dir)
    stderr.print(f"report: {built.html or run_dir.path / 'report.md'}")


def store_verdicts(run_dir: RunDirectory, campaign: Path, mode: str, results: list[CheckResult]) -> bool:
    """Keep the verdicts in the run directory (check.json, for its report.html); a directory this user cannot
    write (a shared reference run) is said, not an error: the check itself stands."""
    from pih.report.verdicts import write_verdicts

    try:
        written = write_verdicts(run_dir, campaign_file=campaign, mode=mode, results=results)
    except OSError as exc:
        stderr.print(f"warning: the verdicts were not stored in {run_dir.path} ({exc})")
        return False
    stderr.print(f"verdicts: {written}")
    return True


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
    from pih.config import changed_keys
    from pih.errors import InputError
    from pih.load import project_of
    from pih.report.expectations import portable_campaign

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
    """The blessed reference rows (strict JSON lines, as `pih.store.parse_rows` reads a run's); a missing, empty,
    cut-short or corrupt file is bad input naming the line."""
    from pih.errors import InputError
    from pih.store import parse_rows

    if not path.is_file():
        raise InputError(f"{path}: the blessed reference rows are missing; {BLESS_AGAIN}")
    rows, _ = parse_rows(path.read_bytes(), path, fix=lambda number: f"A corrupt reference: {BLESS_AGAIN}",
                         allow_cut=False)  # fmt: skip
    if not rows:
        raise InputError(f"{path}: the blessed reference rows file is empty, a corrupt reference; {BLESS_AGAIN}")
    return rows


def print_results(name: str, mode: str, results: list[CheckResult]) -> None:
    """One campaign's expectations as a table, then what fell outside with the reason."""
    from rich.table import Table
    from rich.text import Text

    table = Table(title=f"{name}: {mode}", title_justify="left")
    detects = any(r.detects for r in results)
    for column in ("check", "value", "expected", *(["smallest change it detects"] if detects else []), "result"):
        table.add_column(column, overflow="fold")
    for r in results:
        cells = [r.name, r.value, r.expected, *([r.detects or "–"] if detects else []), "pass" if r.passed else "FAIL"]
        table.add_row(*(Text(c) for c in cells))
    stdout.print(table)
    for r in results:
        if not r.passed:
            detail = f". {r.detail}" if r.detail else ""
            stdout.print(Text(f"  FAIL {r.name}: {r.value}; expected {r.expected}{detail}"))


def bless_run(target: Path, *, campaign: Path | None, configs: Path | None, models: Path | None) -> None:
    """Write the campaign's `expect:` block (and its reference rows beside it) from the finished run `target`.

    Temporaries a bless cut short left behind are removed first. The rows file is written first, then the
    campaign (validated as a dot-file beside it, then renamed over it), each in one atomic step: a kill before
    the second step leaves the old campaign naming the new rows by another SHA-256, which `pih check` refuses
    (exit 2) until the campaign is blessed again."""
    from pih.config.editing import temporary_of, with_expect_block, write_atomically
    from pih.config.expect import ExpectSpec
    from pih.errors import InputError
    from pih.load import load_campaign
    from pih.report.bless import blessed_expect
    from pih.report.expectations import check_run, reference_rows_text, rows_sha256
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
    expected = spec.row_count()
    if len(rows) != expected:
        raise InputError(f"--bless {target}: {len(rows)} rows, the campaign makes {expected}")
    rows_file = f"{path.stem}.reference.jsonl"
    rows_path = path.with_name(rows_file)
    trial_file = path.with_name(f".{path.stem}.blessing.yaml")
    for leftover in (trial_file, temporary_of(path), temporary_of(rows_path)):
        if leftover.exists():
            leftover.unlink()
            stderr.print(f"removed {leftover}, left behind by a bless cut short")
    rows_text = reference_rows_text(rows)
    comparisons = list(spec.expect.comparisons) if spec.expect else []
    block = blessed_expect(RunView(manifest, rows), run=str(directory.path), rows_file=rows_file,
                           rows_sha256=rows_sha256(rows_text.encode()), comparisons=comparisons)  # fmt: skip
    expect = ExpectSpec.model_validate(block)
    text = with_expect_block(path.read_text(encoding="utf-8"), block)
    try:
        trial_file.write_text(text, encoding="utf-8")
        load_campaign(trial_file, configs=configs, models=models)  # the written file must load as it stands
        write_atomically(rows_path, rows_text)
        install_campaign(trial_file, path)
    finally:
        trial_file.unlink(missing_ok=True)
    results = check_run(RunView(manifest, rows), expect)
    print_results(spec.name, "blessed from this run", results)
    stderr.print(f"wrote {rows_path} and {path} (expect: {expect.count()} checks)")
    failed = [r.name for r in results if not r.passed]
    if failed:
        stderr.print(
            f"warning: the reference run itself fails: {'; '.join(failed)}. Checks of this campaign will "
            "fail the same way until the claim or the strategy changes"
        )
    typer.echo(str(path))


def install_campaign(written: Path, path: Path) -> None:
    """The second write of a bless: the validated campaign file renamed over the old one (one atomic step)."""
    with written.open("rb") as handle:
        os.fsync(handle.fileno())
    os.replace(written, path)
