"""A paper's report: the classification accuracy a paper gives is compared with pih's, clustered by trial."""

from __future__ import annotations

import pytest

from pih.report.paper_report import HOLDS, LOWER, TOO_FEW, comparisons
from pih.report.stats import clustered_interval
from pih.report.view import RunView

CAMPAIGN = {"name": "c", "trials": 12, "reference": {"source": "t", "strategies": {"pv": {"accuracy": 0.9}}}}
ARMS = [{"label": "pv", "strategy": "position_vector", "variant": None, "params": {}, "robot_params": {},
         "sensor_params": {}}]  # fmt: skip


def rows(correct: list[int], total: list[int]) -> list[dict]:
    pairs = enumerate(zip(correct, total, strict=True))
    return [{"trial": i, "strategy": "pv", "status": "ok", "success": True, "time_s": 1.0, "initial_error": {},
             "classifications": n, "correct": c} for i, (c, n) in pairs]  # fmt: skip


def test_a_papers_accuracy_is_compared_with_the_clustered_interval() -> None:
    correct, total = [3, 4, 2, 4, 3, 4, 4, 3, 4, 2, 4, 3], [4] * 12
    (found,) = [c for c in comparisons("c", RunView({"campaign": CAMPAIGN, "arms": ARMS}, rows(correct, total)))
                if c.measure == "classification accuracy"]  # fmt: skip
    assert found.value == pytest.approx(sum(correct) / 48) and found.n == 12 and found.paper == 0.9
    assert (found.low, found.high) == pytest.approx(clustered_interval(correct, total))
    assert found.verdict == (LOWER if found.high < 0.9 else HOLDS)
    few = comparisons("c", RunView({"campaign": CAMPAIGN, "arms": ARMS}, rows(correct[:3], total[:3])))
    assert [c.verdict for c in few if c.measure == "classification accuracy"] == [TOO_FEW]


def test_a_campaigns_report_nests_one_level_down_with_its_links_through_its_folder() -> None:
    from pathlib import Path

    from pih.report.paper_report import nested_report

    text = "# c\n\n## Figures\n\n![Figure 1](a.png)\n\n([PDF](a.pdf)) [x](https://e.org/a) [y](#top)\n"
    nested = nested_report(text, Path("c"))
    assert nested.splitlines()[0] == "## c" and "### Figures" in nested
    assert "![Figure 1](c/a.png)" in nested and "[PDF](c/a.pdf)" in nested
    assert "[x](https://e.org/a)" in nested and "[y](#top)" in nested  # absolute links and anchors stay


def test_a_papers_other_values_are_compared_with_the_fields_mean() -> None:
    values = {"power_w": 1.0, "absent": 2.0}
    campaign = {"name": "c", "trials": 12, "reference": {"source": "t", "strategies": {"pv": {"values": values}}}}
    power = [0.9, 1.1, 1.0, 0.95, 1.05, 1.2, 0.8, 1.0, 1.1, 0.9, 1.0, 1.0]
    records = [{**r, "power_w": w} for r, w in zip(rows([1] * 12, [1] * 12), power, strict=True)]
    records[0]["status"] = "invalid"  # an invalid trial's value is not counted
    found = [c for c in comparisons("c", RunView({"campaign": campaign, "arms": ARMS}, records))
             if c.measure.startswith("mean ")]  # fmt: skip
    assert [c.measure for c in found] == ["mean power_w"] and found[0].n == 11
    assert found[0].value == pytest.approx(sum(power[1:]) / 11) and found[0].verdict == HOLDS
