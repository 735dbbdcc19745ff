"""Read a spec file into a resolved document and validate it against a spec model (no plugin is consulted).

Plugin-defined keys (a scene's geometry, a robot's or sensor's keys, a strategy's params) are checked
afterwards by `pih.load`, which knows the plugins; this module keeps the document so their errors can
name the file and line too.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from pih.config.fragments import Resolver
from pih.config.messages import describe_validation_error
from pih.config.project import Project
from pih.config.source import Document, Source
from pih.errors import InputError

SpecModel = TypeVar("SpecModel", bound=BaseModel)


def load_document(path: Path, project: Project, **overrides: Any) -> Document:
    """The file with its fragments expanded; keyword overrides that are not None replace top-level keys."""
    doc = Resolver(project).load(path)
    doc.data.update({k: v for k, v in overrides.items() if v is not None})
    return doc


def document_from_dict(data: dict[str, Any], *, source: str) -> Document:
    """A document for already-resolved data (a manifest's campaign): errors then name `source`."""
    return Document(data=json.loads(json.dumps(data)), sources={(): [Source(Path(source), None)]})


def validate(doc: Document, model: type[SpecModel]) -> SpecModel:
    """The document as `model`; every problem is reported with its file, line and key."""
    try:
        return model.model_validate(doc.data)
    except ValidationError as err:
        raise InputError(describe_validation_error(err, doc, model)) from None
