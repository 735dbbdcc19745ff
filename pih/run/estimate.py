"""What a campaign costs before it runs: the first trials of every arm timed, one trial to a core, and scaled to
the campaign's size. The prediction is measured, not modelled: an arm's simulated seconds per trial and its
real-time factor on one core come from its own sampled trials (the same starts the campaign begins with)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

from pih.config import Arm, CampaignSpec
from pih.run.executors import make_executor
from pih.run.plan import plan
from pih.trial import TrialTask, run_trial, scene_for


@dataclass(frozen=True)
class SampledTrial:
    """What one sampled trial cost: its campaign and arm, simulated and wall seconds, and how it ended."""

    campaign: str
    label: str
    simulated_s: float
    wall_s: float
    status: str
    reason: str


@dataclass(frozen=True)
class ArmEstimate:
    """One arm's trials and the mean cost of its sampled ones (None where no sampled trial ran cleanly)."""

    label: str
    trials: int
    sampled: int
    simulated_s_per_trial: float | None
    wall_s_per_trial: float | None
    problem: str = ""  # why the arm has no estimate (its first sampled trial's reason)


@dataclass(frozen=True)
class CampaignEstimate:
    """A campaign's predicted cost, from its arms' samples."""

    name: str
    arms: tuple[ArmEstimate, ...]

    @property
    def rows(self) -> int:
        return sum(arm.trials for arm in self.arms)

    @property
    def complete(self) -> bool:
        """Whether every arm has an estimate (an arm whose model is missing has none)."""
        return all(arm.wall_s_per_trial is not None for arm in self.arms)

    @property
    def simulated_s(self) -> float:
        return sum(arm.trials * (arm.simulated_s_per_trial or 0.0) for arm in self.arms)

    @property
    def serial_wall_s(self) -> float:
        """Wall seconds on one core: every arm's trials at its sampled wall time per trial."""
        return sum(arm.trials * (arm.wall_s_per_trial or 0.0) for arm in self.arms)

    @property
    def real_time_factor(self) -> float | None:
        return self.simulated_s / self.serial_wall_s if self.serial_wall_s > 0 else None

    def wall_s(self, cores: int) -> float:
        """Predicted wall seconds on `cores` workers: the serial time split evenly, and never less than the
        longest trial (a worker runs one trial at a time). Pool start-up and the last worker's tail are left out."""
        longest = max((arm.wall_s_per_trial or 0.0 for arm in self.arms), default=0.0)
        return max(self.serial_wall_s / max(1, min(cores, self.rows)), longest)


def sample_tasks(spec: CampaignSpec, sample: int) -> list[TrialTask]:
    """The first `sample` trials of every arm, untraced and unfilmed (the trial's own speed)."""
    tasks = plan(spec)
    return [replace(tasks.task(trial, a), trace=False, video=None)
            for a, arm in enumerate(tasks.arms) for trial in range(min(sample, arm.trials))]  # fmt: skip


def time_trial(item: tuple[str, TrialTask]) -> SampledTrial:
    """Run one sampled trial in this worker and say what it cost (a module-level function: the pool pickles it)."""
    campaign, task = item
    scene_for(task.scenario)  # built once per worker in a campaign too: not part of a trial's cost
    row = run_trial(task).row
    return SampledTrial(campaign, task.strategy.label, float(row["time_s"]), float(row["wall_s"]), row["status"],
                        str(row["reason"]))  # fmt: skip


def estimate_campaigns(specs: Sequence[CampaignSpec], *, sample: int = 1, jobs: int = 1,
                       on_trial: Callable[[SampledTrial], None] | None = None) -> list[CampaignEstimate]:  # fmt: skip
    """Time the first `sample` trials of every arm of every campaign on `jobs` workers (one trial to a core), the
    longest arms first so the last worker does not run alone, and scale each arm's mean to its trials."""
    items = [(spec.name, task) for spec in specs for task in sample_tasks(spec, sample)]
    items.sort(key=lambda item: -item[1].limits.time_budget_s)
    timed: dict[tuple[str, str], list[SampledTrial]] = {}
    executor = make_executor(jobs)
    try:
        for result in executor.map_unordered(time_trial, items):
            timed.setdefault((result.campaign, result.label), []).append(result)
            if on_trial is not None:
                on_trial(result)
    finally:
        executor.close()
    return [CampaignEstimate(spec.name, tuple(_arm_estimate(arm, timed.get((spec.name, arm.label), ()))
                                              for arm in spec.arms())) for spec in specs]  # fmt: skip


def _arm_estimate(arm: Arm, samples: Sequence[SampledTrial]) -> ArmEstimate:
    """An arm's mean cost over its sampled trials that ran (ok or invalid: both cost their seconds); an arm whose
    sampled trials all ended in an error (a missing model) has none, and says why."""
    ran = [s for s in samples if s.status != "error"]
    if not ran:
        problem = samples[0].reason.splitlines()[0] if samples else "not sampled"
        return ArmEstimate(arm.label, arm.trials, len(samples), None, None, problem)
    return ArmEstimate(arm.label, arm.trials, len(ran), sum(s.simulated_s for s in ran) / len(ran),
                       sum(s.wall_s for s in ran) / len(ran))  # fmt: skip
