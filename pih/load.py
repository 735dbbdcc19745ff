"""Campaign files to validated, resolved specs: what only the plugins know is checked here, before anything runs.

`pih.config` checks the shape of a campaign; this module looks up each name it uses (scene, robot, sensors,
strategies), validates their keys against the plugin's own `Params` (filling in defaults, so the manifest
holds every value a trial used: a key added after specs were first hashed is left out of the resolved spec at
its default, and each arm's record lists its robot's and sensors' params in full), resolves model files against
the project's models folder, and refuses what cannot run: a strategy whose robot or primitives the scene lacks,
a tilt on a scene without a wrist, a missing or mismatched model. Every message names the file, line and key.
A missing model is collected as a warning instead when the caller asks (`pih validate` without `--strict`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError

from pih.cards import file_hash
from pih.config import CampaignSpec, InitialErrorSpec, ModelFile, RobotSpec, ScenarioSpec, SensorSpec, StrategySpec
from pih.config.campaign import MAX_ROWS
from pih.config.loading import document_from_dict, load_document, validate
from pih.config.messages import describe_validation_error, key_path
from pih.config.project import Project, find_project
from pih.config.source import Document
from pih.errors import InputError, MissingModel, ModelFileError
from pih.registry import Registry
from pih.sim.robots import ROBOTS, Robot
from pih.sim.scenes import SCENES, Scene, build_scene
from pih.sim.sensors import SENSORS
from pih.strategies import STRATEGIES, PaperCriterion, Strategy

SpecModel = TypeVar("SpecModel", bound=BaseModel)


def load_campaign(
    path: str | Path,
    *,
    trials: int | None = None,
    seed: int | None = None,
    configs: Path | None = None,
    models: Path | None = None,
    warnings: list[MissingModel] | None = None,
) -> CampaignSpec:
    """Read, resolve and validate a campaign file with every plugin check (`trials`, `seed`: CLI overrides).

    With a `warnings` list, a model file that is not trained yet is appended there (its message located in the
    campaign, its `path` and the `training` command that makes it), not raised.
    """
    return load_spec(path, CampaignSpec, configs=configs, models=models, warnings=warnings, trials=trials, seed=seed)


def load_spec(
    path: str | Path,
    model: type[SpecModel],
    *,
    configs: Path | None = None,
    models: Path | None = None,
    warnings: list[MissingModel] | None = None,
    edit: Callable[[dict[str, Any]], None] | None = None,
    **overrides: Any,
) -> SpecModel:
    """Any spec with a `scenario:` (a campaign, a training set-up), fragments expanded and plugins checked; the
    top-level keys in `overrides` replaced, then `edit` given the document's data to change in place (a derived
    campaign: `pih sensitivity`)."""
    path = Path(path)
    project = project_of(path, configs=configs, models=models)
    document = load_document(path, project, **overrides)
    if edit is not None:
        edit(document.data)
    return _Checker(document, project, warnings).check(model)


def training_kind(path: str | Path) -> str:
    """The `kind:` a training file names (`segmentation`), or `classifiers` when it names none (the SVMs)."""
    try:
        data = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError):
        return "classifiers"  # load_spec reports what is wrong with the file
    kind = data.get("kind") if isinstance(data, dict) else None
    return kind if isinstance(kind, str) else "classifiers"


def campaign_from_manifest(manifest: dict[str, Any], *, source: str) -> CampaignSpec:
    """The resolved campaign a manifest recorded, checked again against the installed plugins."""
    paths = manifest.get("paths") or {}
    configs, models = (Path(paths[k]) if paths.get(k) else None for k in ("configs", "models"))
    project = find_project(None, configs=configs if configs and configs.is_dir() else None, models=models)
    return _Checker(document_from_dict(manifest["campaign"], source=source), project, None).check(CampaignSpec)


def project_of(path: Path, *, configs: Path | None = None, models: Path | None = None) -> Project:
    """The project a campaign file resolves its fragments and models in."""
    return find_project(path.parent, configs=configs, models=models)


def arm_records(spec: CampaignSpec) -> list[dict[str, Any]]:
    """What the report needs of each arm, from the plugins: the strategy and its params (the variant's merged in),
    whether it inserts, the scene's facts, and the robot's and sensors' params in full (a key the resolved spec
    leaves out at its default, `pih.config.base.added_key`, is here with its value)."""
    records = []
    for arm in spec.arms():
        facts = SCENES.get(arm.scenario.scene).facts(arm.scenario)
        robot = ROBOTS.get(arm.scenario.robot.kind).Params.model_validate(arm.scenario.robot.params)
        sensors = {n: SENSORS.get(s.kind).Params.model_validate(s.params) for n, s in arm.scenario.sensors.items()}
        records.append(
            {
                "label": arm.label,
                "strategy": arm.strategy.name,
                "variant": arm.variant,
                "inserts": bool(STRATEGIES.get(arm.strategy.name).inserts),
                "criterion": _criterion(STRATEGIES.get(arm.strategy.name).criterion),
                "scenario": arm.scenario.name,
                "scene": arm.scenario.scene,
                "sensors": {name: s.kind for name, s in arm.scenario.sensors.items()},
                "facts": asdict(facts),
                "params": arm.strategy.params,
                "robot_params": _in_full(robot),
                "sensor_params": {name: _in_full(params) for name, params in sensors.items()},
            }
        )
    return records


def _criterion(criterion: PaperCriterion | None) -> dict[str, str] | None:
    """The strategy's paper's own success rule, for the report's headline (None: ground truth is the headline)."""
    return None if criterion is None else asdict(criterion)


def _in_full(params: BaseModel) -> dict[str, Any]:
    """Every field of a plugin's params as JSON values, those its dump leaves out at their default included."""
    dumped = params.model_dump(mode="json")
    return {name: dumped.get(name, getattr(params, name)) for name in type(params).model_fields}


class _Checker:
    """The plugin checks of one document, each error located in it."""

    def __init__(self, doc: Document, project: Project, warnings: list[MissingModel] | None) -> None:
        self.doc = doc
        self.project = project
        self.warnings = warnings

    def check(self, model: type[SpecModel]) -> SpecModel:
        """The document as `model`: plugin names first, then its shape, then what the plugins know."""
        self.names()
        return self.resolve(validate(self.doc, model))

    def resolve(self, spec: SpecModel) -> SpecModel:
        scenario = self.scenario(spec.scenario, ("scenario",))  # type: ignore[attr-defined]
        if not isinstance(spec, CampaignSpec):
            if isinstance(getattr(spec, "out", None), str):  # a training set-up writes into the models folder
                self._model_path(spec.out, ("out",))  # type: ignore[attr-defined]
            return spec.model_copy(update={"scenario": scenario})
        self.size(spec)
        self.initial_error(scenario, spec.initial_error, ("initial_error",))
        strategies = [self.strategy(s, ("strategies", i)) for i, s in enumerate(spec.strategies)]
        model_files = set().union(*(model_fields(STRATEGIES.get(s.name).Params) for s in strategies))
        variants = [v.model_copy(update={"params": self._resolve_models(v.params, model_files, ("variants", i))})
                    for i, v in enumerate(spec.variants)]  # fmt: skip
        resolved = spec.model_copy(update={"scenario": scenario, "strategies": strategies, "variants": variants})
        for i, strategy in enumerate(strategies):
            self.runnable(strategy, scenario, ("strategies", i))
            self.campaign_check(strategy, resolved, ("strategies", i), f"({strategy.label})")
        self.variants(resolved)
        self.videos(resolved)
        return resolved

    def videos(self, spec: CampaignSpec) -> None:
        """A campaign that films its traced trials needs the video extra and a camera its scene has: said at
        validation, with the line, as the run would refuse it."""
        video = spec.video_spec()
        if video is None or not spec.trace_trials:
            return
        from pih.video import require_encoder
        from pih.video.cameras import refuse_unknown_cameras

        at: tuple[Any, ...] = ("video",)
        try:
            require_encoder("video:")
            scenarios = [arm.scenario for arm in spec.arms()]
            refuse_unknown_cameras(video.camera, scenarios, lambda s: build_scene(s).model,
                                   what="video.camera:")  # fmt: skip
        except InputError as exc:
            raise InputError(f"{self.doc.locate(at)}: {exc}") from None

    # ------------------------------------------------------------------ pieces

    def names(self) -> None:
        """Look up every plugin name the document uses before its shape is checked: an unknown name is the
        first thing to say (a misspelt strategy otherwise shows up as a reference to a missing label)."""
        data = self.doc.data
        scenario = data.get("scenario") if isinstance(data, dict) else None
        if isinstance(scenario, dict):
            for registry, at in ((SCENES, ("scenario", "scene")), (ROBOTS, ("scenario", "robot", "kind"))):
                value = _at(data, at)
                if isinstance(value, str):
                    self._plugin(registry, value, at)
            for name, sensor in (
                (scenario.get("sensors") or {}).items() if isinstance(scenario.get("sensors"), dict) else ()
            ):
                if isinstance(sensor, dict) and isinstance(sensor.get("kind"), str):
                    self._plugin(SENSORS, sensor["kind"], ("scenario", "sensors", name, "kind"))
        strategies = data.get("strategies") if isinstance(data, dict) else None
        for i, strategy in enumerate(strategies if isinstance(strategies, list) else []):
            if isinstance(strategy, dict) and isinstance(strategy.get("name"), str):
                self._plugin(STRATEGIES, strategy["name"], ("strategies", i, "name"))

    def size(self, spec: CampaignSpec) -> None:
        """A run holds at most MAX_ROWS rows (trials × arms)."""
        rows = spec.row_count()
        if rows > MAX_ROWS:
            arms = rows // spec.trials
            raise InputError(
                f"{self.doc.locate(('trials',))}: trials: {spec.trials} trials × {arms} arm(s) = {rows:,} rows; a run "
                f"holds at most {MAX_ROWS:,}: split the study into campaigns with other seeds (got {spec.trials})"
            )

    def scenario(self, scenario: ScenarioSpec, at: tuple[Any, ...]) -> ScenarioSpec:
        """Scene, robot and sensors looked up; their keys validated, defaults filled in."""
        scene = self._plugin(SCENES, scenario.scene, (*at, "scene"))
        geometry = self.params(scene.Params, scenario.geometry, (*at, "geometry"))
        if scenario.robot.kind not in scene.robots:
            raise InputError(
                f"{self.doc.locate((*at, 'robot', 'kind'))}: {key_path((*at, 'robot', 'kind'))}: scene {scene.name!r} "
                f"mounts its peg on {' or '.join(map(repr, scene.robots))}, not {scenario.robot.kind!r}"
            )
        robot = self._plugin(ROBOTS, scenario.robot.kind, (*at, "robot", "kind"))
        robot_params = self.params(robot.Params, scenario.robot.params, (*at, "robot"))
        sensors = {}
        for name, sensor in scenario.sensors.items():
            cls = self._plugin(SENSORS, sensor.kind, (*at, "sensors", name, "kind"))
            params = self.params(cls.Params, sensor.params, (*at, "sensors", name))
            if params["mount"] not in scene.mounts:
                where = (*at, "sensors", name, "mount")
                raise InputError(
                    f"{self.doc.locate(where)}: {key_path(where)}: scene {scene.name!r} has no mount "
                    f"{params['mount']!r}; its mounts: {', '.join(scene.mounts)}"
                )
            sensors[name] = SensorSpec(kind=sensor.kind, **params)
        for name, kind in robot.required_sensors(robot.Params.model_validate(robot_params)).items():
            if name not in sensors or sensors[name].kind != kind:
                have = ", ".join(f"{n} ({s.kind})" for n, s in sensors.items()) or "none"
                raise InputError(
                    f"{self.doc.locate((*at, 'sensors'))}: {key_path((*at, 'sensors'))}: the {robot.name} reads a "
                    f"{kind} sensor named {name!r}; the scenario's sensors: {have}"
                )
        return scenario.model_copy(
            update={"geometry": geometry, "robot": RobotSpec(kind=scenario.robot.kind, **robot_params),
                    "sensors": sensors}
        )  # fmt: skip

    def initial_error(self, scenario: ScenarioSpec, error: InitialErrorSpec, at: tuple[Any, ...]) -> None:
        """A tilt needs a wrist: refuse starting errors the scene cannot apply."""
        scene = SCENES.get(scenario.scene)
        if error.orientation is not None and "tilt" not in scene.features:
            raise InputError(
                f"{self.doc.locate(at)}: {key_path(at)}.orientation: scene {scene.name!r} has no rotational freedom "
                f"to apply a tilt (got {error.orientation.model_dump()}); scenes with a wrist: "
                f"{', '.join(_scenes_with({'tilt'})) or 'none'}"
            )
        if error.deflection is not None and "turn" not in scene.features:
            raise InputError(
                f"{self.doc.locate(at)}: {key_path(at)}.deflection: scene {scene.name!r} has no sixth joint to turn "
                f"the peg off registration; scenes with one: {', '.join(_scenes_with({'turn'})) or 'none'}"
            )
        if error.light is not None:
            known = scene.light_conditions(scenario)
            unknown = [name for name in error.light.conditions if name not in known]
            if unknown:
                raise InputError(
                    f"{self.doc.locate((*at, 'light'))}: {key_path(at)}.light.conditions: "
                    f"{', '.join(map(repr, unknown))} not among scenario {scenario.name!r}'s light conditions "
                    f"({', '.join(sorted(known)) or 'none'})"
                )

    def strategy(self, strategy: StrategySpec, at: tuple[Any, ...]) -> StrategySpec:
        cls = self._plugin(STRATEGIES, strategy.name, (*at, "name"))
        params = self.params(cls.Params, strategy.params, (*at, "params"))
        return strategy.model_copy(update={"params": self._resolve_models(params, model_fields(cls.Params), at)})

    def runnable(self, strategy: StrategySpec, scenario: ScenarioSpec, at: tuple[Any, ...]) -> None:
        """The strategy drives the scenario's robot kind, and the scene gives it every primitive it needs."""
        cls: type[Strategy] = STRATEGIES.get(strategy.name)
        scene: type[Scene] = SCENES.get(scenario.scene)
        robot: type[Robot] = ROBOTS.get(scenario.robot.kind)
        where = f"{self.doc.locate(at)}: {key_path(at)} ({strategy.label})"
        if cls.robot != robot.name:
            raise InputError(
                f"{where}: strategy {cls.name!r} drives a {cls.robot}, and scenario {scenario.name!r} has a "
                f"{robot.name}"
            )
        missing = sorted(cls.needs - scene.features)
        if missing:
            wanted = ", ".join(f"{f} ({robot.optional_features.get(f, 'unknown feature')})" for f in missing)
            others = _scenes_with(cls.needs)
            raise InputError(
                f"{where}: strategy {cls.name!r} needs the {robot.name} primitives {wanted}, which scene "
                f"{scene.name!r} does not give its {robot.name}; scenes that do: {', '.join(others) or 'none'}"
            )

    def campaign_check(self, strategy: StrategySpec, campaign: CampaignSpec, at: tuple[Any, ...], name: str) -> None:
        """The strategy's own check of the campaign (a model file it needs); model problems carry `pih train`."""
        cls = STRATEGIES.get(strategy.name)
        params = cls.Params.model_validate(strategy.params)
        try:
            for field in model_fields(cls.Params):
                value = getattr(params, field)
                if isinstance(value, str) and not Path(value).is_file():
                    raise MissingModel(Path(value), f"params.{field}: {value} not found")
            cls.check_campaign(params, campaign)
        except ModelFileError as exc:
            training, where = self.project.training_command(exc.path), self.doc.locate(at)
            message = f"{where}: {key_path(at)} {name}: {exc}; {training}"
            if isinstance(exc, MissingModel) and self.warnings is not None:
                self.warnings.append(MissingModel(exc.path, message, training=training, where=where))
                return
            raise type(exc)(exc.path, message, training=training, where=where) from None
        except InputError as exc:
            raise InputError(f"{self.doc.locate(at)}: {key_path(at)} {name}: {exc}") from None

    def variants(self, spec: CampaignSpec) -> None:
        """Each variant's merged scenario, errors and params valid on their own (named by the variant), and
        each strategy runnable in the campaign as that variant makes it."""
        for i, variant in enumerate(spec.variants):
            at = ("variants", i)
            try:
                arms = spec.model_copy(update={"variants": [variant]}).arms()
            except ValidationError as err:
                problems = "; ".join(f"{key_path(e['loc'])}: {e['msg']}" for e in err.errors())
                raise InputError(f"{self.doc.locate(at)}: {key_path(at)} ({variant.name!r}): {problems}") from None
            scenario = self.scenario(arms[0].scenario, (*at, "scenario"))
            self.initial_error(scenario, arms[0].initial_error, (*at, "initial_error"))
            as_run = spec.model_copy(update={"scenario": scenario, "initial_error": arms[0].initial_error,
                                             "variants": []})  # fmt: skip
            for arm in arms:
                cls = STRATEGIES.get(arm.strategy.name)
                self.params(cls.Params, arm.strategy.params, (*at, "params"))
                self.runnable(arm.strategy, scenario, at)
                self.campaign_check(arm.strategy, as_run, at, f"({variant.name!r})")

    # ------------------------------------------------------------------ helpers

    def params(self, model: type[BaseModel], data: dict[str, Any], at: tuple[Any, ...]) -> dict[str, Any]:
        """`data` validated by a plugin's `Params`, defaults filled in, as JSON-ready values."""
        try:
            return model.model_validate(data).model_dump(mode="json")
        except ValidationError as err:
            raise InputError(describe_validation_error(err, self.doc, model, at)) from None

    def _plugin(self, registry: Registry[Any], name: str, at: tuple[Any, ...]) -> Any:
        try:
            return registry.get(name)
        except InputError as exc:
            raise InputError(f"{self.doc.locate(at)}: {key_path(at)}: {exc}") from None

    def _resolve_models(self, params: dict[str, Any], fields: set[str], at: tuple[Any, ...]) -> dict[str, Any]:
        """Model-file params (`fields`) named relative to the models folder, as absolute paths inside it."""
        return {k: str(self._model_path(v, (*at, "params", k))) if k in fields and isinstance(v, str) else v
                for k, v in params.items()}  # fmt: skip

    def _model_path(self, value: str, at: tuple[Any, ...]) -> Path:
        """`value` resolved in the models folder; one that leaves it is an InputError at its key."""
        try:
            return self.project.model_path(value)
        except InputError as exc:
            raise InputError(f"{self.doc.locate(at)}: {key_path(at)}: {exc}") from None


def model_files(spec: CampaignSpec) -> list[Path]:
    """Every model file the campaign's arms read that exists, by its resolved path, once each."""
    files: dict[str, None] = {}
    for arm in spec.arms():
        fields = model_fields(STRATEGIES.get(arm.strategy.name).Params)
        for name in sorted(fields):
            value = arm.strategy.params.get(name)
            if isinstance(value, str) and Path(value).is_file():
                files[value] = None
    return [Path(f) for f in files]


def model_digests(spec: CampaignSpec) -> dict[str, str]:
    """SHA-256 of every model file the campaign's arms read, by its resolved path: what a run's rows depend on
    beyond code, campaign and seed (`pih check`'s exact mode compares them)."""
    return {str(path): file_hash(path) for path in model_files(spec)}


def _at(data: Any, path: tuple[Any, ...]) -> Any:
    for key in path:
        if not isinstance(data, dict):
            return None
        data = data.get(key)
    return data


def model_fields(model: type[BaseModel]) -> set[str]:
    """The fields of a Params model marked `ModelFile`."""
    return {name for name, info in model.model_fields.items() if any(isinstance(m, ModelFile) for m in info.metadata)}


def _scenes_with(features: set[str] | frozenset[str]) -> list[str]:
    found = []
    for name in SCENES.names():
        try:
            if set(features) <= SCENES.get(name).features:
                found.append(name)
        except InputError:
            continue
    return found
