"""Plan a campaign into trial tasks: trial-major, each trial's starting error drawn once and shared by all arms.

A plan is lazy: `Plan[i]` draws task i when it is asked for, so a campaign of a million trials costs nothing to
plan, and an executor draws tasks as its workers free up. The number of rows one run may hold is bounded
(`MAX_ROWS`, checked when the campaign is loaded).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import overload

from pih.config import Arm, CampaignSpec
from pih.errors import InputError
from pih.registry import close_matches
from pih.rows import RowKey
from pih.sampling import sample_initial_error
from pih.seeding import error_rng, trial_seed
from pih.sim.scenes import SCENES
from pih.trial import TrialTask


@dataclass(frozen=True)
class Plan(Sequence[TrialTask]):
    """Trials × arms, trial-major, drawn on demand. Where every arm runs every trial, task i is trial i // arms of
    arm i % arms; an arm with fewer trials (a variant's `trials`) drops out after its last, so the plan is a few
    blocks of trials over which the same arms run."""

    spec: CampaignSpec
    arms: tuple[Arm, ...]
    peg_length_mm: tuple[float, ...]

    @cached_property
    def _blocks(self) -> tuple[tuple[int, int, int, tuple[int, ...]], ...]:
        """(first task index, first trial, end trial, arms running them) for each block of trials."""
        ends = sorted({arm.trials for arm in self.arms})
        blocks, index, first = [], 0, 0
        for end in ends:
            running = tuple(a for a, arm in enumerate(self.arms) if arm.trials >= end)
            blocks.append((index, first, end, running))
            index += (end - first) * len(running)
            first = end
        return tuple(blocks)

    def __len__(self) -> int:
        return sum((end - first) * len(running) for _, first, end, running in self._blocks)

    @overload
    def __getitem__(self, index: int) -> TrialTask: ...
    @overload
    def __getitem__(self, index: slice) -> list[TrialTask]: ...
    def __getitem__(self, index: int | slice) -> TrialTask | list[TrialTask]:
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(len(self)))]
        if index < 0:
            index += len(self)
        if not 0 <= index < len(self):
            raise IndexError(f"task {index} of a plan of {len(self)}")
        start, first, _, running = next(b for b in reversed(self._blocks) if b[0] <= index)
        trial, slot = divmod(index - start, len(running))
        return self.task(first + trial, running[slot])

    def __iter__(self) -> Iterator[TrialTask]:
        for index in range(len(self)):
            yield self[index]

    def task(self, trial: int, arm_index: int) -> TrialTask:
        """Trial `trial` of arm `arm_index`: every arm draws from the same stream, so arms whose errors agree
        start from the same place."""
        arm = self.arms[arm_index]
        seed = trial_seed(self.spec.seed, trial)
        error = sample_initial_error(arm.initial_error, error_rng(seed), trial,
                                     peg_length_mm=self.peg_length_mm[arm_index])  # fmt: skip
        strategy = arm.strategy.model_copy(update={"label": arm.label})
        trace = trial in self.spec.trace_trials
        video = self.spec.video_spec() if trace else None  # the traced trials are filmed
        return TrialTask(trial, seed, strategy, error, arm.scenario, self.spec.limits, trace, arm.variant, video)

    def row_keys(self) -> Iterator[RowKey]:
        """Every task's row key, in order, without drawing a start."""
        for _, first, end, running in self._blocks:
            for trial in range(first, end):
                for a in running:
                    yield trial, self.arms[a].label, self.arms[a].variant

    def holds(self, key: RowKey) -> bool:
        """Whether `key` is a row of this plan (its trials and arms)."""
        trial, label, variant = key
        return trial >= 0 and any(a.label == label and a.variant == variant and trial < a.trials for a in self.arms)

    def remaining(self, done: set[RowKey]) -> Iterator[TrialTask]:
        """The tasks whose rows are not in `done`, drawn one at a time."""
        for index, key in enumerate(self.row_keys()):
            if key not in done:
                yield self[index]

    def trial_tasks(self, trial: int) -> list[TrialTask]:
        """Trial `trial` of every arm (what `pih run trial` replays); an InputError names an arm that stops sooner."""
        for arm in self.arms:
            if not 0 <= trial < arm.trials:
                raise InputError(f"trial {trial}: {arm.label!r} runs trials 0..{arm.trials - 1}")
        return [self.task(trial, a) for a in range(len(self.arms))]

    def representatives(self) -> list[TrialTask]:
        """Trial 0 of each arm: what an executor checks before it runs anything (each arm's model files)."""
        return [self.task(0, a) for a in range(len(self.arms))]


def plan(spec: CampaignSpec, *, strategies: list[str] | None = None) -> Plan:
    """Trials × arms, trial-major; trial i's starting error is drawn once per arm from the same stream."""
    chosen = select_strategies(spec, strategies)
    arms = tuple(arm for arm in spec.arms() if arm.label in chosen)
    peg_mm = tuple(SCENES.get(arm.scenario.scene).facts(arm.scenario).peg_length_m * 1e3 for arm in arms)
    return Plan(spec, arms, peg_mm)


def select_strategies(spec: CampaignSpec, names: list[str] | None) -> list[str]:
    """Labels to run: all, or those named by label, strategy name or variant (unknown ones are an InputError)."""
    arms = spec.arms()
    labels = [arm.label for arm in arms]
    if not names:
        return labels
    chosen = []
    for name in names:
        matches = [a.label for a in arms if name in (a.label, a.strategy.label, a.strategy.name, a.variant)]
        if not matches:
            known = labels + [s.name for s in spec.strategies] + [v.name for v in spec.variants]
            raise InputError(
                f"--strategy {name!r}: not in campaign {spec.name!r}{close_matches(name, known)}; "
                f"its strategies: {', '.join(labels)}"
            )
        chosen.extend(m for m in matches if m not in chosen)
    return chosen
