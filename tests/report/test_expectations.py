"""`pih check`'s judgement on synthetic runs: bands, paired comparisons, exact mode, JUnit XML."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import pytest
from pydantic import ValidationError

from pih.config.expect import ArmExpectation, Blessed, ExpectSpec, in_band
from pih.report.bless import blessed_expect
from pih.report.expectations import (
    check_run,
    exact_mode_blocker,
    exact_result,
    judge_comparison,
    portable_campaign_hash,
    reference_paired_results,
)
from pih.report.junit import junit_xml
from pih.report.view import RunView

CODE = {"version": "0.1.0", "commit": "abc", "dirty": False, "source_sha256": "f00d"}
MACHINE = {"machine": "x86_64", "cpu": "GenuineIntel family 6 model 85 Xeon", "flags": ["avx", "avx2", "fma"],
           "blas": "scipy-openblas 0.3.31 Haswell", "libc": "glibc 2.36", "hash": "0123456789abcdef"}  # fmt: skip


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
        "float_identity": MACHINE,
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


def test_exact_mode_needs_the_reference_machine_floating_point() -> None:
    reference = make_run({"fast": FAST, "slow": SLOW})
    stamp = Blessed.model_validate(blessed_expect(reference, run="r", rows_file="r.jsonl", comparisons=[])["blessed"])
    assert stamp.float_identity == MACHINE
    avx512 = {**MACHINE, "flags": ["avx", "avx2", "avx512f", "fma"], "cpu": "AuthenticAMD family 25 EPYC",
              "hash": "fedcba9876543210"}  # fmt: skip
    blocker = exact_mode_blocker(dict(reference.manifest, float_identity=avx512), stamp)
    assert blocker.startswith("this machine's floating point differs from the reference's (")
    assert "+avx512f" in blocker and "EPYC" in blocker
    old = {k: v for k, v in reference.manifest.items() if k != "float_identity"}  # a manifest from before the record
    assert "unknown" in exact_mode_blocker(old, stamp)
    unblessed = stamp.model_copy(update={"float_identity": None})
    assert "unknown" in exact_mode_blocker(reference.manifest, unblessed)


def shifted(trials: list[tuple[bool, float]], by: float) -> list[tuple[bool, float]]:
    """The same outcomes, each success `by` seconds later, with a little noise either way."""
    return [(ok, t + by + (0.01 if i % 2 else -0.01)) if ok else (ok, t) for i, (ok, t) in enumerate(trials)]


def test_a_paired_test_catches_a_slowdown_the_unpaired_band_lets_through() -> None:
    reference = make_run({"fast": FAST, "slow": SLOW})
    expect = blessed(reference)
    run = make_run({"fast": shifted(FAST, 0.2), "slow": SLOW})  # 0.2 s slower on every start: inside the band
    bands = {r.name: r for r in check_run(run, expect, reference=reference)}
    assert bands["fast: mean time of successes"].passed
    assert "(unpaired)" in bands["fast: mean time of successes"].detects
    paired = {r.name: r for r in reference_paired_results("synthetic", run.rows, reference.rows, expect,
                                                          confidence=0.99)}  # fmt: skip
    assert not paired["fast: paired time (t)"].passed
    assert paired["fast: paired time (t)"].detail == "the run is slower than the reference on the same starts"
    assert paired["slow: paired time (t)"].passed and paired["slow: paired time (t)"].detects.startswith(
        "a shift of ±0 s"
    )
    half = float(paired["fast: paired time (t)"].detects.split("±")[1].split(" s")[0])
    assert 0 < half < 0.02  # the noise, not the spread of times between starts, sets what the paired test sees


def test_mcnemar_against_the_reference_needs_seven_lost_trials_at_99_percent() -> None:
    reference = make_run({"fast": FAST, "slow": SLOW})
    expect = blessed(reference)
    six = [(False, 60.0)] * 6 + FAST[6:]  # 6 of the 18 successes lost: ½⁶ = 0.016, not shown at α = 0.01
    seven = [(False, 60.0)] * 7 + FAST[7:]  # ½⁷ = 0.0078: shown
    for trials, passed in ((six, True), (seven, False)):
        run = make_run({"fast": trials, "slow": SLOW})
        results = reference_paired_results("synthetic", run.rows, reference.rows, expect, confidence=0.99)
        result = {r.name: r for r in results}["fast: paired success (McNemar)"]
        assert result.passed is passed
        assert result.detects == "7 lost of 20 (35.0 %), none gained"
    few = make_run({"fast": [(True, 5.0)] * 5 + [(False, 60.0)] * 15, "slow": SLOW})
    result = reference_paired_results("synthetic", few.rows, few.rows, blessed(few), confidence=0.99)[0]
    assert result.detects == "no loss: it takes 7 lost, the reference has 5 successes"


def test_a_paired_check_pairs_only_the_same_starts() -> None:
    reference = make_run({"fast": FAST, "slow": SLOW})
    other = make_run({"fast": [(False, 60.0)] * 20, "slow": SLOW})
    for row in other.rows:
        row["seed"] += 1  # other starts: nothing pairs, nothing is shown
    results = reference_paired_results("synthetic", other.rows, reference.rows, blessed(reference), confidence=0.99)
    assert all(r.passed for r in results)
    assert results[0].value.startswith("0/0 vs the reference's 0/0")
    rounded = make_run({"fast": FAST, "slow": SLOW})
    for row in rounded.rows:  # another machine's libm rounds a derived error otherwise: still the same start
        row["initial_error"]["x_mm"] = row["initial_error"]["x_mm"] * (1 + 2e-16) + 1e-17
    results = reference_paired_results("synthetic", rounded.rows, reference.rows, blessed(reference), confidence=0.99)
    assert results[0].value.startswith("18/20 vs the reference's 18/20")


@pytest.mark.parametrize(
    ("bands", "message"),
    [
        ({"success_rate": [1.5, 2.0]}, "a rate lies in [0, 1]"),
        ({"success_rate": [-0.1, 0.5]}, "a rate lies in [0, 1]"),
        ({"success_rate": [float("nan"), float("nan")]}, "finite"),
        ({"mean_time_s": [float("-inf"), float("inf")]}, "finite"),
        ({"mean_time_s": [-1.0, 2.0]}, "a time is not negative"),
        ({"mean_time_s": [3.0, 2.0]}, "low is above high"),
        ({"accuracy_min": 1.2}, "less than or equal to 1"),
    ],
)
def test_a_band_is_finite_ordered_and_in_its_figure_range(bands: dict, message: str) -> None:
    with pytest.raises(ValidationError, match=re.escape(message)):
        ArmExpectation.model_validate(bands)


def test_exact_mode_lists_the_trials_and_fields_that_changed() -> None:
    reference = make_run({"fast": FAST, "slow": SLOW})
    rows = [dict(r) for r in reference.rows]
    assert exact_result("synthetic", rows, reference.rows).passed
    rows[3]["time_s"] += 0.001
    rows[3]["wall_s"] = 9.0  # wall time never counts
    result = exact_result("synthetic", rows[:-1], reference.rows)
    assert not result.passed
    assert "trial 3 of 'fast': time_s" in result.detail and "trial 19 of 'slow': missing" in result.detail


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
