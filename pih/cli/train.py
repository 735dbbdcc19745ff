"""`pih train`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table
from rich.text import Text

from pih.campaign import default_jobs
from pih.cli.common import exit_codes, stdout
from pih.learn.config import TrainingSpec
from pih.learn.train import comparison, train_models
from pih.spec import load_spec


def _pct(value: float | None) -> str:
    return "–" if value is None else f"{100 * value:.2f} %"


def _num(value: float | None) -> str:
    return "–" if value is None else f"{value:.2f}"


@exit_codes
def train(
    path: Annotated[Path, typer.Argument(help="Training YAML (configs/training/...).")],
    out: Annotated[Path | None, typer.Option(help="Folder for dataset and models (default: the file's `out`).")] = None,
    jobs: Annotated[int, typer.Option(min=0, help="Worker processes; 0 means all cores.")] = 0,
) -> None:
    """Collect the F/T dataset in simulation and train the GA-, PSO- and grid-tuned SVM classifiers.

    Deterministic from the file's seed. Writes dataset.csv and <method>_svm.joblib with a .json card each.

    Example: pih train configs/training/huang_circular.yaml
    """
    spec = load_spec(path, TrainingSpec)
    target = out or Path(spec.out)
    _, models = train_models(spec, out=target, jobs=jobs or default_jobs(), source=str(path))
    table = Table(title=f"{spec.name}: {len(models)} classifiers", title_justify="left")
    columns = ["method", "C", "g", "CV accuracy", "test accuracy", "paper C", "paper g", "paper CV", "paper test"]
    for column in columns:
        table.add_column(column, justify="left" if column == "method" else "right")
    for row in comparison(spec, models):
        cells = [row["method"], _num(row["C"]), _num(row["gamma"]), _pct(row["cv_accuracy"]),
                 _pct(row["test_accuracy"]), _num(row["paper_C"]), _num(row["paper_gamma"]),
                 _pct(row["paper_cv_accuracy"]), _pct(row["paper_test_accuracy"])]  # fmt: skip
        table.add_row(*(Text(c) for c in cells))
    stdout.print(table)
    typer.echo(str(target))
