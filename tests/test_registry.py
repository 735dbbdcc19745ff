"""Strategy registry: entry points (a third-party plugin), duplicates, unknown names."""

from __future__ import annotations

import sys
import textwrap
from pathlib import Path

import pytest

from pih.errors import InputError
from pih.registry import Registry
from pih.strategies import STRATEGIES, Strategy


@pytest.fixture
def plugin_package(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    """An installed-looking distribution `pih-wiggle` whose entry point registers strategy `wiggle`."""
    (tmp_path / "pih_wiggle.py").write_text(
        textwrap.dedent(
            '''
            from pih.strategies import Outcome, Strategy, StrategyParams

            class WiggleParams(StrategyParams):
                press_n: float = 5.0

            class Wiggle(Strategy):
                """Press, then give up: the smallest plugin there is."""
                name = "wiggle"
                Params = WiggleParams

                def run(self, rig, rng):
                    rig.touch_down(self.params.press_n)
                    return Outcome(False, "wiggle never searches")
            '''
        )
    )
    dist = tmp_path / "pih_wiggle-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: pih-wiggle\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text("[pih.strategies]\nwiggle = pih_wiggle:Wiggle\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    STRATEGIES.reload()
    yield
    sys.modules.pop("pih_wiggle", None)
    STRATEGIES.reload()


def test_entry_point_plugin_is_listed_and_runs(plugin_package, write_campaign, tmp_path: Path) -> None:
    from typer.testing import CliRunner

    from pih.cli import app
    from tests.conftest import small_campaign

    assert "wiggle" in STRATEGIES.names() and "spiral" in STRATEGIES.names()
    runner = CliRunner()
    listed = runner.invoke(app, ["list", "strategies"])
    assert "wiggle: Press, then give up" in listed.stdout and "press_n = 5.0" in listed.stdout
    data = small_campaign(trials=1, strategies=[{"name": "wiggle", "params": {"press_n": 4.0}}], reference=None)
    result = runner.invoke(
        app, ["run", "campaign", str(write_campaign(data)), "--out", str(tmp_path / "r"), "--jobs", "1"]
    )
    assert result.exit_code == 0, result.output
    assert "wiggle never searches" in (tmp_path / "r" / "report.md").read_text()


def test_duplicate_name_is_rejected() -> None:
    registry: Registry[Strategy] = Registry("strategy", "pih.no-such-group")

    class A:
        name = "same"

    class B:
        name = "same"

    registry.register(A)
    registry.register(A)  # the same class again is harmless
    with pytest.raises(InputError, match="registered twice"):
        registry.register(B)


def test_unknown_name_lists_known() -> None:
    with pytest.raises(InputError, match=r"unknown strategy 'spirall' \(did you mean 'spiral'\?\); known: .*spiral"):
        STRATEGIES.get("spirall")
