"""Strategy registry: entry points (a third-party plugin), duplicates, ambiguous names, unknown names."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from pih.errors import InputError
from pih.registry import Registry
from pih.strategies import STRATEGIES, Strategy

WIGGLE = '''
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


def install_fake_distribution(folder: Path, dist: str, module: str, entries: str) -> None:
    """A module and an installed-looking distribution (dist-info with entry points) on sys.path."""
    (folder / f"{module}.py").write_text(WIGGLE)
    info = folder / f"{dist.replace('-', '_')}-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(entries)


@pytest.fixture
def plugin_package(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    """An installed-looking distribution `pih-wiggle` whose entry point registers strategy `wiggle`."""
    install_fake_distribution(tmp_path, "pih-wiggle", "pih_wiggle", "[pih.strategies]\nwiggle = pih_wiggle:Wiggle\n")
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


@pytest.fixture
def two_distributions_offer_wiggle(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    for dist, module in (("pih-wiggle", "pih_wiggle"), ("other-wiggle", "other_wiggle")):
        install_fake_distribution(tmp_path, dist, module, f"[pih.strategies]\nwiggle = {module}:Wiggle\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    STRATEGIES.reload()
    yield
    for module in ("pih_wiggle", "other_wiggle"):
        sys.modules.pop(module, None)
    STRATEGIES.reload()


def test_a_name_two_distributions_offer_is_refused_alone(two_distributions_offer_wiggle, write_campaign) -> None:
    from typer.testing import CliRunner

    from pih.cli import app
    from tests.conftest import small_campaign

    with pytest.raises(InputError, match=r"'wiggle' is offered by 2 installed distributions: .*pih-wiggle 1.0"):
        STRATEGIES.get("wiggle")
    assert STRATEGIES.get("spiral").name == "spiral"  # every other name still works
    listed = CliRunner().invoke(app, ["list", "strategies"])
    assert listed.exit_code == 0
    assert "wiggle: AMBIGUOUS, offered by" in listed.stdout and "other-wiggle 1.0" in listed.stdout
    assert "spiral: Press the peg" in listed.stdout
    runner = CliRunner()
    assert runner.invoke(app, ["validate", str(write_campaign(small_campaign(), "ok.yaml"))]).exit_code == 0
    bad = runner.invoke(app, ["validate", str(write_campaign(small_campaign(strategies=[{"name": "wiggle"}])))])
    assert bad.exit_code == 2 and "strategies[0].name" in bad.stderr and "pih-wiggle" in bad.stderr


def test_a_plugin_is_imported_only_when_asked_for(plugin_package) -> None:
    assert "wiggle" in STRATEGIES.names() and "pih_wiggle" not in sys.modules
    STRATEGIES.get("wiggle")
    assert "pih_wiggle" in sys.modules
