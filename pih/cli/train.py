"""`pih train`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from pih.cli.common import ModelsOption, TrainingConfigsOption, exit_codes, stderr, stdout

STAGES = {
    "samples": "F/T samples",
    "ga": "GA generations",
    "pso": "PSO iterations",
    "grid": "grid points",
    "surface": "CV surface points",
    "frames": "training frames",
    "test frames": "held-out frames",
    "epochs": "epochs",
}


def _pct(value: float | None) -> str:
    return "–" if value is None else f"{100 * value:.2f} %"


def _num(value: float | None, digits: int = 2) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


@exit_codes
def train(
    path: Annotated[Path, typer.Argument(metavar="CONFIG", help="Training YAML (configs/training/...).")],
    out: Annotated[
        Path | None,
        typer.Option(
            metavar="DIR", help="Folder for dataset and models (default: the file's `out`, in the models folder)."
        ),
    ] = None,
    jobs: Annotated[int, typer.Option(min=0, metavar="INTEGER", help="Worker processes; 0 means all cores.")] = 0,
    configs: TrainingConfigsOption = None,
    models: ModelsOption = None,
) -> None:
    """Train what a training file describes: the F/T dataset and the GA-, PSO- and grid-tuned SVM classifiers
    (paper 000, circular stage), or, with `kind: segmentation`, rendered frames and the segmentation net
    (square stage; needs the vision extra).

    Deterministic from the file's seed. Writes dataset.csv and <method>_svm.skops with a .json card each (and,
    if the file asks, cv_surface.png: the CV accuracy over (C, g) with each search's optimum), or segnet.eqx and
    its card, into the file's `out` folder inside the models folder (--models, $PIH_MODELS,
    else the project's models/).

    Paper 000's classifiers: configs/training/huang_circular.yaml (8-11 min on 2 cores); its segmentation net:
    configs/training/huang_square.yaml.

    \b
    Example (the small classifier the CI regression campaigns use, about 15 s):
    pih train configs/training/regression.yaml
    """
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    from pih.load import project_of, training_kind

    segmentation = training_kind(path) == "segmentation"
    spec = training_spec(path, configs=configs, models=models)
    target = out or project_of(path, configs=configs, models=models).model_path(spec.out)
    progress = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(),
                        console=stderr)  # fmt: skip
    bars: dict[str, int] = {}

    def on_progress(stage: str, done: int, total: int) -> None:
        if stage not in bars:
            for earlier in bars.values():  # a search that stopped early (flat fitness) is done
                progress.update(earlier, completed=progress.tasks[earlier].total)
            bars[stage] = progress.add_task(STAGES.get(stage, stage), total=total)
        progress.update(bars[stage], completed=done, total=total)

    if segmentation:
        _train_segmentation(spec, target, str(path), progress, on_progress, bars)
        return
    _train_classifiers(spec, target, str(path), jobs, progress, on_progress, bars)


def training_spec(path: Path, *, configs: Path | None, models: Path | None) -> Any:
    """The training set-up at `path`, validated: a classifiers' TrainingSpec, or for `kind: segmentation` the
    square stage's net's (only that one imports the vision extra's modules). Its JSON form is the card's
    `training`: what `pih reproduce` compares to tell a model trained on another set-up."""
    from pih.learn.config import TrainingSpec
    from pih.load import load_spec, training_kind

    if training_kind(path) == "segmentation":
        from pih.learn.segmentation import SegmentationTrainingSpec

        return load_spec(path, SegmentationTrainingSpec, configs=configs, models=models)
    return load_spec(path, TrainingSpec, configs=configs, models=models)


def _train_segmentation(spec, target, source, progress, on_progress, bars) -> None:
    from rich.table import Table
    from rich.text import Text

    from pih.learn.segmentation import train_segmentation

    with progress:
        net = train_segmentation(spec, out=target, source=source, progress=on_progress)
        for bar in bars.values():
            progress.update(bar, completed=progress.tasks[bar].total)
    card = net.card
    table = Table(title=f"{spec.name}: segmentation net", title_justify="left")
    for column in ("held-out loss", "held-out mean IoU", "paper loss", "paper mean IoU", "frames", "train s"):
        table.add_column(column, justify="right")
    table.add_row(*(Text(c) for c in (_num(card["test_loss"], 3), _num(card["test_mean_iou"], 3),
                                       _num(spec.reference.loss, 3), _num(spec.reference.mean_iou, 3),
                                       str(card["dataset"]["train_images"]), f"{card['train_s']:.0f}")))  # fmt: skip
    stdout.print(table)
    typer.echo(str(net.path))


def _train_classifiers(spec, target, source, jobs, progress, on_progress, bars) -> None:
    from rich.table import Table
    from rich.text import Text

    from pih.learn.surface import SURFACE_PNG
    from pih.learn.train import comparison, train_models
    from pih.run.executors import default_jobs

    with progress:
        _, trained = train_models(spec, out=target, jobs=jobs or default_jobs(), source=source,
                                  progress=on_progress)  # fmt: skip
        for bar in bars.values():
            progress.update(bar, completed=progress.tasks[bar].total)
    table = Table(title=f"{spec.name}: {len(trained)} classifiers", title_justify="left")
    columns = ["method", "C", "g", "CV accuracy", "test accuracy", "paper C", "paper g", "paper CV", "paper test"]
    for column in columns:
        table.add_column(column, justify="left" if column == "method" else "right")
    for row in comparison(spec, trained):
        cells = [row["method"], _num(row["C"]), _num(row["gamma"]), _pct(row["cv_accuracy"]),
                 _pct(row["test_accuracy"]), _num(row["paper_C"]), _num(row["paper_gamma"]),
                 _pct(row["paper_cv_accuracy"]), _pct(row["paper_test_accuracy"])]  # fmt: skip
        table.add_row(*(Text(c) for c in cells))
    stdout.print(table)
    if spec.cv_surface is not None:
        typer.echo(f"CV-accuracy surface with each search's optimum: {target / SURFACE_PNG}")
    typer.echo(str(target))
