"""Campaign, scenario, strategy and sampler specs (pydantic), and the YAML loading that names bad input.

A campaign may name reusable fragments from `configs/` instead of copying them:
`scenario: round_60mm` loads `configs/scenarios/round_60mm.yaml`, and
`scenario: {from: round_60mm, geometry: {friction: 0.5}}` loads it and overrides a key.
The same holds for `physics:` inside a scenario and for each entry of `strategies:`.
Every error names the file, the key path, the bad value and, for a misspelt key or name, close matches.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal, TypeVar, Union, get_args, get_origin

import yaml
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    NonNegativeFloat,
    NonNegativeInt,
    PositiveFloat,
    PositiveInt,
    ValidationError,
    field_validator,
    model_validator,
)

from pih.errors import InputError
from pih.registry import close_matches

Vector3 = tuple[float, float, float]


class Strict(BaseModel):
    """Base of every spec: unknown keys are errors and specs are immutable once loaded."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class PhysicsSpec(Strict):
    """MuJoCo solver settings; the defaults are those measured stable at 0.1 mm clearance (DESIGN.md 5)."""

    timestep_s: PositiveFloat = 0.001
    integrator: Literal["implicitfast", "implicit", "euler", "rk4"] = "implicitfast"
    cone: Literal["elliptic", "pyramidal"] = "elliptic"
    impratio: PositiveFloat = 10.0
    solver: Literal["newton", "cg", "pgs"] = "newton"
    iterations: PositiveInt = 100
    tolerance: PositiveFloat = 1e-8
    solref: tuple[float, float] = (0.002, 1.0)
    solimp: tuple[float, float, float] = (0.95, 0.99, 0.0001)
    margin_mm: NonNegativeFloat = 0.005
    multiccd: bool = False


class SensorSpec(Strict):
    """The wrist force/torque sensor: sampling, seeded white noise (1 sigma), constant bias, low-pass."""

    sample_period_s: PositiveFloat = 0.001
    noise_force_n: NonNegativeFloat = 0.0
    noise_moment_nm: NonNegativeFloat = 0.0
    bias_force_n: Vector3 = (0.0, 0.0, 0.0)
    bias_moment_nm: Vector3 = (0.0, 0.0, 0.0)
    lowpass_hz: PositiveFloat | None = None
    tare_s: NonNegativeFloat = 0.05


class RigSpec(Strict):
    """The robot holding the peg: a stiff in-plane position servo and an axial force (admittance) axis."""

    servo_stiffness_n_per_m: PositiveFloat = 1.0e5
    servo_damping_ratio: PositiveFloat = 1.0
    axial_damping_n_s_per_m: PositiveFloat = 1000.0
    approach_gap_mm: PositiveFloat = 0.5
    touch_force_n: PositiveFloat = 2.0
    press_ramp_s: PositiveFloat = 0.1
    spin_ramp_s: PositiveFloat = 0.2
    max_penetration_fraction: Annotated[float, Field(gt=0, le=1)] = 0.2


class ScenarioSpec(Strict):
    """A scene (registered builder + its geometry), its physics preset, the rig and the sensor."""

    name: str
    scene: str
    description: str = ""
    physics: PhysicsSpec = PhysicsSpec()
    geometry: dict[str, Any] = {}
    rig: RigSpec = RigSpec()
    sensor: SensorSpec = SensorSpec()

    @field_validator("scene")
    @classmethod
    def _known_scene(cls, scene: str) -> str:
        from pih.sim.scenes import SCENES

        return _registered(SCENES, scene)


class UniformDisc(Strict):
    """Offset uniform over a disc (area-uniform, not radius-uniform)."""

    kind: Literal["uniform_disc"]
    radius_mm: PositiveFloat


class UniformSquare(Strict):
    """Offset uniform over a square of side 2·half_width centred on the hole axis."""

    kind: Literal["uniform_square"]
    half_width_mm: PositiveFloat


class Normal(Strict):
    """Offset with independent normal x and y, optionally redrawn beyond max_mm."""

    kind: Literal["normal"]
    sigma_mm: PositiveFloat
    max_mm: PositiveFloat | None = None


class Fixed(Strict):
    """The same offset in every trial (a sweep over another error, or a floor with no hole)."""

    kind: Literal["fixed"]
    x_mm: float = 0.0
    y_mm: float = 0.0


class OrientationCone(Strict):
    """Tilt of the peg axis: azimuth uniform in [0, 360), inclination uniform in [0, max_deg]."""

    kind: Literal["cone"]
    max_deg: Annotated[float, Field(gt=0, lt=90)]


class AzimuthSweep(Strict):
    """Tilt of the peg axis by `inclination_deg` toward azimuths 0, step, 2·step, ... (trial i: (i mod n)·step),
    so trials = repetitions × 360/step covers each direction equally (paper 001, III-B)."""

    kind: Literal["azimuth_sweep"]
    inclination_deg: Annotated[float, Field(gt=0, lt=90)]
    azimuth_step_deg: Annotated[float, Field(gt=0, le=360)] = 10.0


PositionError = Annotated[Union[UniformDisc, UniformSquare, Normal, Fixed], Field(discriminator="kind")]  # noqa: UP007
OrientationError = Annotated[Union[OrientationCone, AzimuthSweep], Field(discriminator="kind")]  # noqa: UP007
_UNION_TAGS = {"uniform_disc", "uniform_square", "normal", "fixed", "cone", "azimuth_sweep"}


class InitialErrorSpec(Strict):
    """How each trial's starting error is drawn; the same draw is used for every strategy."""

    position: PositionError
    orientation: OrientationError | None = None


class LimitsSpec(Strict):
    """Per-trial simulated-time budget and the safety stop (|F| ≥ 50 N or |M| ≥ 5 N·m, paper 000 IV)."""

    time_budget_s: PositiveFloat = 60.0
    max_force_n: PositiveFloat = 50.0
    max_moment_nm: PositiveFloat = 5.0


class StrategySpec(Strict):
    """One strategy of a campaign: registered name, the label its rows carry, and its validated params."""

    name: str
    label: str = ""
    params: dict[str, Any] = {}

    @field_validator("name")
    @classmethod
    def _known_strategy(cls, name: str) -> str:
        from pih.strategies import STRATEGIES

        return _registered(STRATEGIES, name)

    @model_validator(mode="after")
    def _default_label(self) -> StrategySpec:
        if not self.label:
            object.__setattr__(self, "label", self.name)
        return self


def _registered(registry: Any, name: str) -> str:
    try:
        registry.get(name)
    except InputError as exc:
        raise ValueError(str(exc)) from None
    return name


class ReferenceRow(Strict):
    """What the paper reports for one strategy: printed beside the simulation, never fed into it."""

    success_rate: Annotated[float, Field(ge=0, le=1)] | None = None
    mean_time_s: NonNegativeFloat | None = None
    std_time_s: NonNegativeFloat | None = None
    accuracy: Annotated[float, Field(ge=0, le=1)] | None = None
    mean_abs_error_deg: NonNegativeFloat | None = None
    std_error_deg: NonNegativeFloat | None = None
    note: str = ""


class ReferenceSpec(Strict):
    """The paper's figures: per strategy label, and per row of a paper table the report rebuilds
    (`table`: row name → figures, e.g. Table II's "within 2 mm"); printed beside, never fed in."""

    source: str
    strategies: dict[str, ReferenceRow] = {}
    table: dict[str, ReferenceRow] = {}


class VariantSpec(Strict):
    """One arm of a sweep: overrides deep-merged into the campaign's scenario, every strategy's params and the
    initial error. Each strategy runs once per variant, labelled "<label> [<variant>]", from the same starts."""

    name: Annotated[str, Field(min_length=1)]
    scenario: dict[str, Any] = {}
    params: dict[str, Any] = {}
    initial_error: dict[str, Any] = {}


@dataclass(frozen=True)
class Arm:
    """What one labelled column of a campaign runs: a strategy under one variant's scenario and errors."""

    label: str
    variant: str | None
    strategy: StrategySpec
    scenario: ScenarioSpec
    initial_error: InitialErrorSpec


class CampaignSpec(Strict):
    """A randomized campaign: `trials` starts drawn from `seed`, each run by every strategy."""

    name: Annotated[str, Field(pattern=r"^[A-Za-z0-9_.-]+$")]
    description: str = ""
    seed: NonNegativeInt
    trials: PositiveInt
    scenario: ScenarioSpec
    initial_error: InitialErrorSpec
    limits: LimitsSpec = LimitsSpec()
    strategies: Annotated[list[StrategySpec], Field(min_length=1)]
    reference: ReferenceSpec | None = None
    trace_trials: list[NonNegativeInt] = []
    variants: list[VariantSpec] = []

    def arms(self) -> list[Arm]:
        """Strategies × variants, in the campaign's order (one arm per strategy when there are no variants)."""
        if not self.variants:
            return [Arm(s.label, None, s, self.scenario, self.initial_error) for s in self.strategies]
        arms = []
        for variant in self.variants:
            scenario = ScenarioSpec.model_validate(_deep_merge(self.scenario.model_dump(), variant.scenario))
            error = InitialErrorSpec.model_validate(_deep_merge(self.initial_error.model_dump(), variant.initial_error))
            for s in self.strategies:
                strategy = s.model_copy(update={"params": _deep_merge(s.params, variant.params)})
                arms.append(Arm(f"{s.label} [{variant.name}]", variant.name, strategy, scenario, error))
        return arms

    @model_validator(mode="after")
    def _labels_unique_and_referenced(self) -> CampaignSpec:
        names = [v.name for v in self.variants]
        if len(set(names)) != len(names):
            repeated = sorted({n for n in names if names.count(n) > 1})
            raise ValueError(f"variant names must be unique; repeated: {', '.join(repeated)}")
        labels = [s.label for s in self.strategies]
        dupes = sorted({x for x in labels if labels.count(x) > 1})
        if dupes:
            raise ValueError(f"strategy labels must be unique; repeated: {', '.join(dupes)}")
        labels += [f"{s.label} [{v}]" for v in names for s in self.strategies]
        if self.reference:
            for label in self.reference.strategies:
                if label not in labels:
                    raise ValueError(
                        f"reference.strategies names {label!r}, which is no strategy label of this campaign"
                        f"{close_matches(label, labels)}; labels: {', '.join(labels)}"
                    )
        return self

    def content_hash(self) -> str:
        """SHA-256 of the resolved spec: resume refuses a run directory whose hash differs."""
        return spec_hash(self)


def spec_hash(spec: BaseModel) -> str:
    text = json.dumps(spec.model_dump(mode="json"), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


# --------------------------------------------------------------------------- YAML with locations


@dataclass
class _Source:
    """Where a subtree of the resolved document was written: its file and its YAML node."""

    path: Path
    node: yaml.Node | None


@dataclass
class _Document:
    """A resolved document and, for each key path, the source that wrote it (longest prefix wins)."""

    data: Any
    sources: dict[tuple[Any, ...], list[_Source]] = field(default_factory=dict)

    def locate(self, path: tuple[Any, ...]) -> str:
        """'file:line' of the deepest source that holds `path` (overrides come before fragments)."""
        for cut in range(len(path), -1, -1):
            for src in self.sources.get(path[:cut], []):
                line = _line_of(src.node, path[cut:])
                if line is not None:
                    return f"{src.path}:{line}"
        return str(self.sources[()][0].path)


FRAGMENT_KINDS = {"scenario": "scenarios", "physics": "physics", "strategy": "strategies"}


def read_yaml(path: Path) -> tuple[Any, yaml.Node | None]:
    """The data and node tree of one YAML file; a missing file or bad syntax is an InputError."""
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise InputError(f"{path}: file not found") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        data = yaml.safe_load(text)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        where = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark else str(path)
        raise InputError(f"{where}: YAML syntax error: {exc.problem or exc}") from None
    except yaml.YAMLError as exc:
        raise InputError(f"{path}: YAML error: {exc}") from None
    _reject_duplicate_keys(path, node)
    return data, node


def _reject_duplicate_keys(path: Path, node: yaml.Node | None) -> None:
    if isinstance(node, yaml.MappingNode):
        seen: set[str] = set()
        for key, value in node.value:
            if key.value in seen:
                raise InputError(f"{path}:{key.start_mark.line + 1}: key {key.value!r} appears twice")
            seen.add(key.value)
            _reject_duplicate_keys(path, value)
    elif isinstance(node, yaml.SequenceNode):
        for item in node.value:
            _reject_duplicate_keys(path, item)


def _line_of(node: yaml.Node | None, path: tuple[Any, ...]) -> int | None:
    """1-based line of the node at `path` below `node`, or None if the file does not hold that path."""
    found = _subnode(node, path)
    return found.start_mark.line + 1 if found is not None else None


def _subnode(node: yaml.Node | None, path: tuple[Any, ...]) -> yaml.Node | None:
    """The YAML node at key path `path` below `node` (None where the path leaves the tree)."""
    for key in path:
        if isinstance(node, yaml.MappingNode):
            node = next((v for k, v in node.value if k.value == str(key)), None)
        elif isinstance(node, yaml.SequenceNode) and isinstance(key, int) and key < len(node.value):
            node = node.value[key]
        else:
            return None
    return node


def find_configs_dir(start: Path) -> Path:
    """The `configs/` folder for fragments: $PIH_CONFIGS, else the nearest one above `start`, else ./configs."""
    if env := os.environ.get("PIH_CONFIGS"):
        return Path(env)
    for folder in [start.resolve(), *start.resolve().parents]:
        if (folder / "configs").is_dir():
            return folder / "configs"
    return Path("configs")


def fragment_names(configs: Path, kind: str) -> list[str]:
    return sorted(p.stem for p in (configs / FRAGMENT_KINDS[kind]).glob("*.yaml"))


class _Resolver:
    """Expands fragment references in a campaign into one document, remembering where each part came from."""

    def __init__(self, campaign_path: Path) -> None:
        self.configs = find_configs_dir(campaign_path.parent)
        self.doc = _Document(data=None)

    def load(self, path: Path) -> _Document:
        data, node = read_yaml(path)
        if not isinstance(data, dict):
            raise InputError(f"{path}: a campaign must be a mapping of keys, got {type(data).__name__}")
        self.doc.sources[()] = [_Source(path, node)]
        if "scenario" in data:
            data["scenario"] = self._expand("scenario", data["scenario"], ("scenario",), path)
            scenario = data["scenario"]
            if isinstance(scenario, dict) and "physics" in scenario:
                scenario["physics"] = self._expand(
                    "physics", scenario["physics"], ("scenario", "physics"), self._origin(("scenario",))
                )
        if isinstance(data.get("strategies"), list):
            data["strategies"] = [
                self._expand("strategy", item, ("strategies", i), path) for i, item in enumerate(data["strategies"])
            ]
        self.doc.data = data
        return self.doc

    def _origin(self, prefix: tuple[Any, ...]) -> Path:
        return self.doc.sources.get(prefix, self.doc.sources[()])[-1].path

    def _expand(self, kind: str, value: Any, prefix: tuple[Any, ...], referrer: Path) -> Any:
        """A fragment name or {from: name, ...overrides} becomes the merged mapping; other values pass."""
        if isinstance(value, str):
            base, overrides = value, {}
        elif isinstance(value, dict) and "from" in value:
            base, overrides = value["from"], {k: v for k, v in value.items() if k != "from"}
            if not isinstance(base, str):
                where = self.doc.locate((*prefix, "from"))
                raise InputError(f"{where}: {key_path(prefix)}.from: expected a fragment name")
        else:
            return value
        path = self._fragment_path(kind, base, prefix, referrer)
        data, node = read_yaml(path)
        if not isinstance(data, dict):
            raise InputError(f"{path}: a {kind} fragment must be a mapping of keys")
        root = self.doc.sources[()][0]
        referrer_node = _subnode(root.node, prefix) if referrer == root.path else None
        self.doc.sources[prefix] = [_Source(referrer, referrer_node), _Source(path, node)]
        return _deep_merge(data, overrides)

    def _fragment_path(self, kind: str, name: str, prefix: tuple[Any, ...], referrer: Path) -> Path:
        if name.endswith((".yaml", ".yml")):
            path = (referrer.parent / name).resolve()
            if path.is_file():
                return path
        else:
            path = self.configs / FRAGMENT_KINDS[kind] / f"{name}.yaml"
            if path.is_file():
                return path
        known = fragment_names(self.configs, kind)
        where = self.doc.locate(prefix)
        raise InputError(
            f"{where}: {key_path(prefix)}: unknown {kind} {name!r}{close_matches(name, known)}; "
            f"known in {self.configs / FRAGMENT_KINDS[kind]}: {', '.join(known) or 'none'}"
        )


def _deep_merge(base: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    merged = dict(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = _deep_merge(merged[key], value)
        else:
            merged[key] = value
    return merged


# --------------------------------------------------------------------------- error messages


def _data_path(data: Any, loc: tuple[Any, ...]) -> tuple[Any, ...]:
    """Pydantic's error location without union tags: the key path as it stands in the YAML."""
    path: list[Any] = []
    for key in loc:
        present = (isinstance(data, dict) and key in data) or (
            isinstance(data, list) and isinstance(key, int) and key < len(data)
        )
        if present:
            data = data[key]
        elif key in _UNION_TAGS:
            continue
        else:
            data = None
        path.append(key)
    return tuple(path)


def key_path(path: tuple[Any, ...]) -> str:
    """('strategies', 0, 'params') -> 'strategies[0].params'."""
    return ".".join(f"[{k}]" if isinstance(k, int) else str(k) for k in path).replace(".[", "[")


def _model_at(model: Any, loc: tuple[Any, ...]) -> type[BaseModel] | None:
    """The pydantic model class that owns the last key of `loc`, for suggesting close key names."""
    current: Any = model
    for key in loc:
        current = _unwrap(current, key)
        if current is None:
            return None
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def _unwrap(annotation: Any, key: Any) -> Any:
    while get_origin(annotation) is Annotated:
        annotation = get_args(annotation)[0]
    origin = get_origin(annotation)
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        if key in annotation.model_fields:
            return annotation.model_fields[key].annotation
        return None
    if origin in (list, tuple) and isinstance(key, int):
        return get_args(annotation)[0]
    if origin is dict:
        return get_args(annotation)[1]
    if origin is Union or str(origin) == "<class 'types.UnionType'>":
        for arg in get_args(annotation):
            while get_origin(arg) is Annotated:
                arg = get_args(arg)[0]
            if isinstance(arg, type) and issubclass(arg, BaseModel):
                kind = arg.model_fields.get("kind")
                if kind is not None and key in get_args(kind.annotation):
                    return arg
        models = [a for a in get_args(annotation) if isinstance(a, type) and issubclass(a, BaseModel)]
        return _unwrap(models[0], key) if len(models) == 1 else None
    return None


def describe_validation_error(
    err: ValidationError, doc: _Document, model: type[BaseModel], prefix: tuple[Any, ...] = ()
) -> str:
    """One line per problem: 'file:line: key.path: message (got value)', with close matches for keys."""
    lines = []
    for item in err.errors():
        loc = prefix + tuple(item["loc"])
        path = _data_path(doc.data, loc)
        dotted = key_path(path)
        message = item["msg"].removeprefix("Value error, ")
        if item["type"] == "extra_forbidden":
            owner = _model_at(model, loc[len(prefix) : -1]) if len(loc) > len(prefix) else model
            fields = list(owner.model_fields) if owner else []
            message = f"unknown key {path[-1]!r}{close_matches(str(path[-1]), fields)}"
            if fields:
                message += f"; allowed: {', '.join(fields)}"
        elif item["type"] == "missing":
            message = "required key is missing"
        elif not isinstance(item["input"], dict | list):
            message += f" (got {item['input']!r})"
        lines.append(f"{doc.locate(path)}: {dotted or '<top>'}: {message}")
    return "\n".join(lines)


# --------------------------------------------------------------------------- public loading

SpecModel = TypeVar("SpecModel", bound=BaseModel)


def load_spec(path: str | Path, model: type[SpecModel], **overrides: Any) -> SpecModel:
    """Read, resolve and validate a YAML spec with a `scenario:` (a campaign, a training set-up, ...).

    Keyword overrides that are not None replace top-level keys (the CLI's --trials, --seed).
    """
    path = Path(path)
    doc = _Resolver(path).load(path)
    doc.data.update({k: v for k, v in overrides.items() if v is not None})
    return _validate(doc, model)


def load_campaign(path: str | Path, *, trials: int | None = None, seed: int | None = None) -> CampaignSpec:
    """Read, resolve and validate a campaign file; scene geometry and strategy params are checked too."""
    return load_spec(path, CampaignSpec, trials=trials, seed=seed)


def campaign_from_dict(data: dict[str, Any], *, source: str = "<manifest>") -> CampaignSpec:
    """Validate an already-resolved campaign (from a manifest), with the same plugin checks."""
    doc = _Document(data=json.loads(json.dumps(data)), sources={(): [_Source(Path(source), None)]})
    return _validate(doc, CampaignSpec)


def _validate(doc: _Document, model: type[SpecModel]) -> SpecModel:
    try:
        spec = model.model_validate(doc.data)
    except ValidationError as err:
        raise InputError(describe_validation_error(err, doc, model)) from None
    return _with_plugin_params(spec, doc)


def _with_plugin_params(spec: SpecModel, doc: _Document) -> SpecModel:
    """Check what only the plugins know: geometry against the scene's Params, each strategy's params
    against its Params and then against the whole campaign (e.g. a model file it needs)."""
    from pih.sim.scenes import SCENES
    from pih.strategies import STRATEGIES

    def checked(registry: Any, name: str, params: dict[str, Any], at: tuple[Any, ...], key: str) -> Any:
        cls = registry.get(name)
        try:
            return cls.Params.model_validate(params).model_dump(mode="json")
        except ValidationError as err:
            raise InputError(describe_validation_error(err, doc, cls.Params, (*at, key))) from None

    scenario = spec.scenario  # type: ignore[attr-defined]
    geometry = checked(SCENES, scenario.scene, scenario.geometry, ("scenario",), "geometry")
    update: dict[str, Any] = {"scenario": scenario.model_copy(update={"geometry": geometry})}
    if isinstance(spec, CampaignSpec):
        SCENES.get(scenario.scene).check_supports(spec.initial_error, where=doc.locate(("initial_error",)))
        update["strategies"] = [
            s.model_copy(update={"params": checked(STRATEGIES, s.name, s.params, ("strategies", i), "params")})
            for i, s in enumerate(spec.strategies)
        ]
    resolved = spec.model_copy(update=update)
    if isinstance(resolved, CampaignSpec):
        _check_variants(resolved, doc, checked)
        for i, strategy in enumerate(resolved.strategies):
            cls = STRATEGIES.get(strategy.name)
            try:
                cls.check_campaign(cls.Params.model_validate(strategy.params), resolved)
            except InputError as exc:
                where = ("strategies", i, "params")
                raise InputError(f"{doc.locate(where)}: {key_path(where)}: {exc}") from None
    return resolved


def _check_variants(spec: CampaignSpec, doc: _Document, checked: Callable[..., Any]) -> None:
    """Each variant's merged scenario, errors and params must be valid on their own (named by the variant),
    and each strategy must accept the campaign as that variant makes it (its `check_campaign` hook)."""
    from pih.sim.scenes import SCENES
    from pih.strategies import STRATEGIES

    for i, variant in enumerate(spec.variants):
        at = ("variants", i)
        try:
            arms = spec.model_copy(update={"variants": [variant]}).arms()
        except ValidationError as err:
            problems = "; ".join(f"{key_path(e['loc'])}: {e['msg']}" for e in err.errors())
            raise InputError(f"{doc.locate(at)}: {key_path(at)} ({variant.name!r}): {problems}") from None
        scenario, error = arms[0].scenario, arms[0].initial_error
        checked(SCENES, scenario.scene, scenario.geometry, (*at, "scenario"), "geometry")
        SCENES.get(scenario.scene).check_supports(error, where=doc.locate((*at, "initial_error")))
        as_run = spec.model_copy(update={"scenario": scenario, "initial_error": error, "variants": []})
        for arm in arms:
            cls = STRATEGIES.get(arm.strategy.name)
            valid = checked(STRATEGIES, arm.strategy.name, arm.strategy.params, at, "params")
            params = cls.Params.model_validate(valid)
            try:
                cls.check_campaign(params, as_run)
            except InputError as exc:
                raise InputError(f"{doc.locate(at)}: {key_path(at)} ({variant.name!r}): {exc}") from None
