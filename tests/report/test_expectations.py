"""`pih check`'s judgement on synthetic runs: bands, paired comparisons, exact mode, JUnit XML."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

from pih.config.expect import Blessed, ExpectSpec, in_band
from pih.report.bless import blessed_expect
from pih.report.expectations import (
    check_run,
    exact_mode_blocker,
    exact_result,
    judge_comparison,
    portable_campaign_hash,
)
from pih.report.junit import junit_xml
from pih.report.view import RunView

CODE = {"version": "0.1.0", "commit": "abc", "dirty": False, "source_sha256": "f00d"}


def make_run(outcomes: dict[str, list[tuple[bool, float]]], *, seed: int = 3) -> RunView:
    """A run whose arms have these (success, time) per trial; every start drawn as in a real run."""
    rows = [
        {"trial": i, "strategy": label, "seed": 1000 + i, "status": "ok", "success": ok, "time_s": t,
         "reason": "" if ok else "budget", "initial_error": {"x_mm": 0.1 * i}, "wall_s": 0.5}
        for label, trials in outcomes.items()
        for i, (ok, t) in enumerate(trials)
    ]  # fmt: skip
    trials = len(next(iter(outcomes.values())))
    manifest = {
        "campaign": {"name": "synthetic", "trials": trials, "seed": seed},
        "arms": [{"label": label, "strategy": "spiral"} for label in outcomes],
        "seed": seed,
        "code": CODE,
        "versions": {"mujoco": "4.0.1", "numpy": "2.4.6"},
        "paths": {"models": "/somewhere/models"},
        "finished": "2026-12-15T00:00:00+00:00",
    }
    return RunView(manifest, rows)


FAST = [(True, 5.0 + 0.1 * i) for i in range(18)] + [(False, 60.0)] * 2
SLOW = [(True, 20.0 + 0.3 * i) for i in range(12)] + [(False, 60.0)] * 8
COMPARISONS = [
    {"name": "fast at most half the slow time", "metric": "time_s", "a": "fast", "relation": "<", "factor": 0.5,
     "b": "slow"},
    {"name": "fast no worse", "metric": "success", "a": "fast", "relation": ">=", "b": "slow"},
]  # fmt: skip


def blessed(view: RunView) -> ExpectSpec:
    from pih.config.expect import Comparison

    block = blessed_expect(view, run="ref", rows_file="ref.jsonl",
                           comparisons=[Comparison.model_validate(c) for c in COMPARISONS])  # fmt: skip
    return ExpectSpec.model_validate(block)


def test_a_rerun_like_the_reference_passes_and_a_shifted_one_fails() -> None:
    reference = make_run({"fast": FAST, "slow": SLOW})
    expect = blessed(reference)
    assert in_band(expect.arms["fast"].success_rate, 0.9) and expect.arms["slow"].errors_max == 0
    assert all(r.passed for r in check_run(reference, expect))

    worse = [(False, 60.0)] * 8 + FAST[8:]  # 10 of 20 instead of 18: far below the band
    results = {r.name: r for r in check_run(make_run({"fast": worse, "slow": SLOW}), expect)}
    assert not results["fast: success rate"].passed
    assert results["slow: success rate"].passed
    assert results["fast no worse"].passed  # 6 trials won by fast alone, 8 by slow alone: p = 0.395, no evidence

    broken = [(False, 60.0)] * 20  # slow alone succeeds in its 12: p = 2^-12, fast is shown worse
    results = {r.name: r for r in check_run(make_run({"fast": broken, "slow": SLOW}), expect)}
    assert not results["fast no worse"].passed
    assert "0 won only by a, 12 only by b" in results["fast no worse"].value
    assert results["fast no worse"].detail == "the test shows the opposite"


def test_a_strict_claim_needs_the_test_to_show_it() -> None:
    reference = make_run({"fast": FAST, "slow": SLOW})
    expect = blessed(reference)
    results = {r.name: r for r in check_run(reference, expect)}
    assert results["fast at most half the slow time"].passed
    close = [(True, 0.5 * t + (0.2 if i % 2 else -0.2)) for i, (_, t) in enumerate(SLOW)]  # half the time, ± noise
    results = {r.name: r for r in check_run(make_run({"fast": close, "slow": SLOW}), expect)}
    assert not results["fast at most half the slow time"].passed
    assert results["fast at most half the slow time"].detail == "the test does not show the claim"


def test_exact_mode_applies_only_to_the_reference_code_campaign_and_libraries() -> None:
    reference = make_run({"fast": FAST, "slow": SLOW})
    stamp = Blessed.model_validate(blessed_expect(reference, run="r", rows_file="r.jsonl", comparisons=[])["blessed"])
    assert exact_mode_blocker(reference.manifest, stamp) is None
    other_seed = make_run({"fast": FAST, "slow": SLOW}, seed=4)
    assert "campaign" in exact_mode_blocker(other_seed.manifest, stamp)
    other_code = dict(reference.manifest, code={**CODE, "source_sha256": "beef"})
    assert "code" in exact_mode_blocker(other_code, stamp)
    other_numpy = dict(reference.manifest, versions={"mujoco": "4.0.1", "numpy": "2.5.0"})
    assert exact_mode_blocker(other_numpy, stamp) == "numpy differ from the reference's"
    moved = dict(reference.manifest, paths={"models": "/elsewhere/models"})
    assert portable_campaign_hash(moved) == portable_campaign_hash(reference.manifest)


def test_exact_mode_lists_the_trials_and_fields_that_changed() -> None:
    reference = make_run({"fast": FAST, "slow": SLOW})
    rows = [dict(r) for r in reference.rows]
    assert exact_result("synthetic", rows, reference.rows).passed
    rows[3]["time_s"] += 0.001
    rows[3]["wall_s"] = 9.0  # wall time never counts
    result = exact_result("synthetic", rows[:-1], reference.rows)
    assert not result.passed
    assert "trial 3 'fast': time_s" in result.detail and "trial 19 'slow': missing" in result.detail


def test_junit_xml_has_one_case_per_expectation_and_the_failures() -> None:
    reference = make_run({"fast": FAST, "slow": SLOW})
    results = check_run(make_run({"fast": [(False, 60.0)] * 20, "slow": SLOW}), blessed(reference))
    root = ET.fromstring(junit_xml(results))
    cases = root.findall("./testsuite/testcase")
    assert root.tag == "testsuites" and len(cases) == len(results)
    failed = [c.get("name") for c in cases if c.find("failure") is not None]
    assert failed == [r.name for r in results if not r.passed] and "fast: success rate" in failed
    assert root.find("testsuite").get("failures") == str(len(failed))


def test_a_subset_of_one_arm_against_its_other_trials_is_decided_by_fisher() -> None:
    from pih.config.expect import Comparison

    near_first = [(i <= 10, 5.0 if i <= 10 else 60.0) for i in range(19)] + [(True, 8.0)]  # x_mm = 0.1 i
    view = make_run({"fast": near_first})
    claim = {"name": "near starts succeed more", "metric": "success", "a": "fast", "b": "fast",
             "within": {"field": "initial_error.x_mm", "max": 1.0}}  # fmt: skip
    result = judge_comparison(view, Comparison.model_validate({**claim, "relation": ">"}), "synthetic")
    # 11/11 inside against 1/9 outside: P = C(12,11) C(8,0) / C(20,11) by the hypergeometric = 12/167960
    assert result.passed and "11/11 inside vs 1/9 outside" in result.value
    assert float(result.value.rsplit("p = ", 1)[1]) == pytest.approx(12 / 167960, rel=1e-2)
    assert not judge_comparison(view, Comparison.model_validate({**claim, "relation": "<="}), "synthetic").passed
    typo = Comparison.model_validate({**claim, "relation": ">=", "within": {"field": "initial_error.xmm", "max": 1}})
    assert judge_comparison(view, typo, "synthetic").detail == "no row of this run has the field 'initial_error.xmm'"
    with pytest.raises(ValueError, match="give `within`"):
        Comparison.model_validate({**claim, "within": None, "relation": ">="})


def test_within_restricts_a_paired_comparison_to_the_trials_it_selects() -> None:
    from pih.config.expect import Comparison

    view = make_run({"fast": FAST, "slow": SLOW})
    claim = Comparison.model_validate({"name": "n", "metric": "success", "a": "fast", "relation": ">", "b": "slow",
                                       "within": {"field": "initial_error.x_mm", "min": 1.15}})  # fmt: skip
    result = judge_comparison(view, claim, "synthetic")  # trials 12-19: fast 6 of 8, slow none
    assert "6/8 vs 0/8 on the same trials" in result.value and result.passed
    assert "on trials with 1.15 ≤ initial_error.x_mm" in result.expected
