"""Where a campaign's fragments and model files come from: its project, never the current directory.

The project of a campaign is the nearest folder at or above the campaign file that holds `configs/`;
`--configs DIR` or `$PIH_CONFIGS` name the configs folder instead (its parent is then the project). A
campaign outside any project uses the shipped one: this checkout, or the copy of `configs/` and
`campaigns/` that an installed wheel carries. Model files resolve against `--models DIR`, `$PIH_MODELS`,
else the project's `models/`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import yaml

import pih
from pih.errors import InputError

CONFIGS_ENV = "PIH_CONFIGS"
MODELS_ENV = "PIH_MODELS"
FRAGMENT_KINDS = {"scenario": "scenarios", "physics": "physics", "strategy": "strategies"}


@dataclass(frozen=True)
class Project:
    """A project's folders: `configs/` (fragments, training set-ups), `campaigns/`, `models/`."""

    configs: Path
    models: Path

    @property
    def root(self) -> Path:
        return self.configs.parent

    @property
    def campaigns(self) -> Path:
        return self.root / "campaigns"

    def fragments(self, kind: str) -> Path:
        """The folder of one kind of fragment (`scenario` → configs/scenarios)."""
        return self.configs / FRAGMENT_KINDS[kind]

    def fragment_names(self, kind: str) -> list[str]:
        return sorted(p.stem for p in self.fragments(kind).glob("*.yaml"))

    def model_path(self, value: str) -> Path:
        """A model file (or training `out` folder) named relative to the models folder, as an absolute path; an
        absolute path must name a place inside it too. A campaign is a file users share: it must not make pih
        read or write outside the folder they chose for models (`..`, or an absolute path elsewhere, is an
        InputError the caller locates). The check is on the path as written (no symlinks followed), so a link the
        user put inside the models folder still works."""
        folder = Path(os.path.normpath(self.models))
        path = Path(os.path.normpath(folder / Path(value).expanduser()))
        if not path.is_relative_to(folder):
            raise InputError(f"names a place outside the models folder {folder} (got {value!r})")
        return path

    def training_config(self, model_path: Path) -> Path | None:
        """The training set-up (configs/training/*.yaml) whose `out` folder holds `model_path`, if one does."""
        for config in sorted((self.configs / "training").glob("*.yaml")):
            try:
                out = (yaml.safe_load(config.read_text()) or {}).get("out")
                folder = self.model_path(out).resolve() if isinstance(out, str) else None
            except (yaml.YAMLError, OSError, AttributeError, InputError):  # InputError: an `out` outside models
                continue
            if folder == model_path.parent.resolve():
                return config
        return None

    def training_command(self, model_path: Path) -> str:
        """How to make `model_path`: the `pih train` command of the training set-up whose `out` is its folder."""
        models_option = "" if self.models == self.root / "models" else f" --models {self.models}"
        if (config := self.training_config(model_path)) is not None:
            return f"train it with: pih train {_shown(config)}{models_option}"
        return f"train it with `pih train <training config>{models_option}` (see {_shown(self.configs / 'training')})"


def shipped_root() -> Path | None:
    """The project pih ships: inside an installed wheel (`pih/_project`), or the checkout pih runs from."""
    package = Path(pih.__file__).resolve().parent
    for root in (package / "_project", package.parent):
        if (root / "configs").is_dir() and (root / "campaigns").is_dir():
            return root
    return None


def project_root_above(start: Path) -> Path | None:
    """The nearest folder at or above `start` that holds `configs/`."""
    start = start.resolve()
    for folder in [start, *start.parents]:
        if (folder / "configs").is_dir():
            return folder
    return None


def find_project(start: Path | None, *, configs: Path | None = None, models: Path | None = None) -> Project:
    """The project of a file in `start` (None: no file, only the options, the environment or the shipped one)."""
    folder = configs or _env_path(CONFIGS_ENV)
    if folder is None:
        root = (project_root_above(start) if start is not None else None) or shipped_root()
        if root is None:
            raise InputError("no configs/ folder: pass --configs DIR or set $PIH_CONFIGS")
        folder = root / "configs"
    elif not folder.is_dir():
        origin = "--configs" if configs else f"${CONFIGS_ENV}"
        raise InputError(f"{origin} {folder}: no such folder")
    folder = folder.resolve()
    model_folder = models or _env_path(MODELS_ENV) or folder.parent / "models"
    return Project(configs=folder, models=model_folder.resolve())


def listed_project(*, configs: Path | None = None, models: Path | None = None) -> tuple[Project, list[Path]]:
    """The project `pih list` shows, and the folders it looked in on the way: the options or environment,
    else the project the current directory is in, else the shipped one."""
    looked: list[Path] = []
    if configs or _env_path(CONFIGS_ENV):
        project = find_project(None, configs=configs, models=models)
        return project, [project.configs]
    here = project_root_above(Path.cwd())
    if here is not None:
        looked.append(here / "configs")
        return find_project(here, models=models), looked
    looked.append(Path.cwd().resolve())
    root = shipped_root()
    if root is None:
        raise InputError(f"no project found: looked above {Path.cwd().resolve()} for configs/; pass --configs DIR")
    looked.append(root / "configs")
    return find_project(root, models=models), looked


def campaign_files(folder: Path) -> list[Path]:
    """The campaign files of a folder: its *.yaml and *.yml, dot-files left out (a temporary a kill left behind,
    an editor's swap copy), for every command that takes a folder of campaigns."""
    return sorted(
        p for p in folder.iterdir() if p.suffix in (".yaml", ".yml") and not p.name.startswith(".") and p.is_file()
    )


def find_campaign(name_or_path: Path, *, configs: Path | None = None) -> Path:
    """A campaign file: the path as given, or a campaign name (`quickstart`) looked up in the `--configs` (or
    `$PIH_CONFIGS`) project, then the project of the current directory, then the shipped project."""
    if name_or_path.is_file() or name_or_path.suffix or len(name_or_path.parts) > 1:
        return name_or_path
    roots = []
    if configs or _env_path(CONFIGS_ENV):
        roots.append(find_project(None, configs=configs).root)
    roots += [r for r in (project_root_above(Path.cwd()), shipped_root()) if r is not None]
    for root in roots:
        candidate = root / "campaigns" / f"{name_or_path}.yaml"
        if candidate.is_file():
            return candidate
    looked = ", ".join(str(r / "campaigns") for r in dict.fromkeys(roots)) or "nowhere"
    raise InputError(f"{name_or_path}: no such file, and no campaign of that name in {looked}")


def _shown(path: Path) -> Path:
    """`path` relative to the current directory when it is below it, else as it is."""
    return path.relative_to(Path.cwd()) if path.is_relative_to(Path.cwd()) else path


def _env_path(name: str) -> Path | None:
    value = os.environ.get(name)
    return Path(value).expanduser() if value else None
