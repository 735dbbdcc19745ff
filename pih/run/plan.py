"""Plan a campaign into trial tasks: trial-major, each trial's starting error drawn once and shared by all arms."""

from __future__ import annotations

from pih.config import CampaignSpec
from pih.errors import InputError
from pih.registry import close_matches
from pih.sampling import sample_initial_error
from pih.seeding import error_rng, trial_seed
from pih.sim.scenes import SCENES
from pih.trial import TrialTask


def plan(spec: CampaignSpec, *, strategies: list[str] | None = None) -> list[TrialTask]:
    """Trials × arms, trial-major; trial i's starting error is drawn once per arm from the same stream."""
    chosen = select_strategies(spec, strategies)
    arms = [arm for arm in spec.arms() if arm.label in chosen]
    peg_mm = {arm.label: SCENES.get(arm.scenario.scene).facts(arm.scenario).peg_length_m * 1e3 for arm in arms}
    tasks = []
    for trial in range(spec.trials):
        seed = trial_seed(spec.seed, trial)
        trace = trial in spec.trace_trials
        for arm in arms:  # every arm draws from the same stream: the same start wherever their errors agree
            error = sample_initial_error(arm.initial_error, error_rng(seed), trial, peg_length_mm=peg_mm[arm.label])
            strategy = arm.strategy.model_copy(update={"label": arm.label})
            tasks.append(TrialTask(trial, seed, strategy, error, arm.scenario, spec.limits, trace, arm.variant))
    return tasks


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
