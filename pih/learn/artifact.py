"""Model artifacts: a skops file and its JSON card (dataset, features, hyperparameters, accuracies, hash).

Campaigns name the `.skops` file relative to the models folder; loading checks the card is there and that the
file is the one the card describes (SHA-256), so a stale or swapped model is refused with a message that says
how to retrain. The card proves only that file and card agree, not that the file is safe: the file is read with
`skops.io`, which builds objects without unpickling, and only a pipeline of the types pih trains
(`TRUSTED_TYPES`) is accepted; anything else is refused by name before it is built. Old joblib files are pickles,
which run whatever code they hold when loaded: they are read only when the user trusts them (`--trust-pickles`,
which sets `$PIH_TRUST_PICKLES` for every process that loads models; a remote Dask worker needs it set itself).
"""

from __future__ import annotations

import functools
import io
import json
import os
import zipfile
from pathlib import Path
from typing import Any

import skops.io
from sklearn.pipeline import Pipeline

from pih.cards import card_path, file_hash, read_checked_card
from pih.errors import ModelFileError

CARD_KIND = "pih.domain_classifier"
SUFFIX = ".skops"
PICKLE_SUFFIX = ".joblib"  # what pih wrote before the skops format: read only with --trust-pickles
TRUST_PICKLES_ENV = "PIH_TRUST_PICKLES"
# The types a pih classifier holds (`pih.learn.search.svm_pipeline`: MinMaxScaler, then the RBF SVC), passed to
# skops as its trusted types and the only estimators accepted in the file. For a model `pih train` wrote,
# `skops.io.get_untrusted_types` reports none (skops 0.16 trusts these classes, numpy arrays and builtins itself);
# naming them keeps the list pih's own, whatever skops trusts by default.
TRUSTED_TYPES = ["sklearn.pipeline.Pipeline", "sklearn.preprocessing._data.MinMaxScaler", "sklearn.svm._classes.SVC"]


def save_model(path: Path, model: Pipeline, card: dict[str, Any]) -> None:
    """Write model (skops) and card atomically (temporary files renamed), the card carrying the model's hash.

    The same model gives the same bytes (`same_bytes`), so a retrained model keeps its hash, and with it a
    regression campaign's exact mode."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_bytes(same_bytes(skops.io.dumps(model)))
    card = {"kind": CARD_KIND, **card, "sha256": file_hash(tmp)}
    tmp_card = card_path(path).with_name(card_path(path).name + ".tmp")
    tmp_card.write_text(json.dumps(card, indent=2, sort_keys=True) + "\n")
    os.replace(tmp, path)
    os.replace(tmp_card, card_path(path))


def same_bytes(archive: bytes) -> bytes:
    """A skops file (a zip) rewritten so the same model gives the same bytes: skops names each array's member and
    marks each object (`__id__`) by the object's address in memory, and stamps members with the time of writing.
    The addresses become numbers in the order the schema meets them (the same object, the same number: what
    skops's references rely on), the members are written in name order with the zip format's earliest date."""
    source = zipfile.ZipFile(io.BytesIO(archive))
    members = set(source.namelist())
    schema = json.loads(source.read("schema.json"))
    ids: dict[int, int] = {}
    files: dict[str, str] = {}

    def renumber(node: Any) -> Any:
        if isinstance(node, list):
            return [renumber(item) for item in node]
        if not isinstance(node, dict):
            return node
        out = {key: renumber(value) for key, value in node.items()}
        if isinstance(node.get("__id__"), int):
            out["__id__"] = ids.setdefault(node["__id__"], len(ids))
        if isinstance(node.get("file"), str) and node["file"] in members:
            out["file"] = files.setdefault(node["file"], f"{len(files)}{Path(node['file']).suffix}")
        return out

    text = json.dumps(renumber(schema), sort_keys=True).encode()
    contents = {files.get(name, name): source.read(name) for name in members if name != "schema.json"}
    contents["schema.json"] = text
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", compression=zipfile.ZIP_DEFLATED) as target:
        for name in sorted(contents):
            member = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            member.compress_type = zipfile.ZIP_DEFLATED
            member.external_attr = 0o644 << 16
            target.writestr(member, contents[name])
    return out.getvalue()


def pickles_trusted() -> bool:
    """Whether the user trusts pickled (joblib) model files: `--trust-pickles`, or `$PIH_TRUST_PICKLES=1`."""
    return os.environ.get(TRUST_PICKLES_ENV) == "1"


def read_card(path: Path) -> dict[str, Any]:
    """The card of the classifier at `path`, after checking both exist and agree (`pih.cards`) and that the file
    is one pih may load (a skops file of trusted types, or a trusted pickle); `pih.load` adds the `pih train`
    command that makes the file to each error's message."""
    card = read_checked_card(path, kind=CARD_KIND, what="classifier")
    if path.suffix != PICKLE_SUFFIX:
        load_model(str(path), card["sha256"])  # built without running code; kept for the trials (cached)
    elif not pickles_trusted():
        _refuse_pickle(path)
    return card


def load_model(path: str, sha256: str) -> Pipeline:
    """The fitted pipeline, loaded once per process for a given file content; a pickle only when trusted."""
    if Path(path).suffix == PICKLE_SUFFIX and not pickles_trusted():
        _refuse_pickle(Path(path))
    return _load(path, sha256)


@functools.lru_cache(maxsize=8)
def _load(path: str, sha256: str) -> Pipeline:
    file = Path(path)
    if file.suffix == PICKLE_SUFFIX:
        import joblib

        return joblib.load(path)
    if file.suffix != SUFFIX:
        raise ModelFileError(file, f"classifier {path}: not a {SUFFIX} file (pih train writes <method>_svm{SUFFIX})")
    try:
        untrusted = [name for name in skops.io.get_untrusted_types(file=path) if name not in TRUSTED_TYPES]
        if untrusted:
            raise ModelFileError(file, f"classifier {path} holds types pih does not trust: {', '.join(untrusted)}")
        model = skops.io.load(path, trusted=TRUSTED_TYPES)
    except ModelFileError:
        raise
    except Exception as exc:  # whatever the file's content makes skops raise: the file is what is wrong
        raise ModelFileError(file, f"classifier {path}: not a readable skops file ({exc!r})") from None
    # The pipeline, then its steps in order: skops itself trusts every scikit-learn estimator, pih only its own.
    found = [_type_name(model)] + ([_type_name(step) for _, step in model.steps] if isinstance(model, Pipeline) else [])
    if found != TRUSTED_TYPES:
        expected = " -> ".join(TRUSTED_TYPES)
        raise ModelFileError(file, f"classifier {path} holds {' -> '.join(found)}, not a pih classifier ({expected})")
    return model


def _type_name(obj: Any) -> str:
    return f"{type(obj).__module__}.{type(obj).__qualname__}"


def _refuse_pickle(path: Path) -> None:
    raise ModelFileError(
        path,
        f"classifier {path} is a joblib pickle, which runs whatever code it holds when loaded: retrain it to write "
        f"a {SUFFIX} file, or pass --trust-pickles if you trust this file",
    )
