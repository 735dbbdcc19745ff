"""The README's plugin example works as printed."""

from __future__ import annotations

import dataclasses
import re

from pih.load import load_campaign
from pih.run.plan import plan
from pih.strategies import STRATEGIES
from pih.trial import run_trial
from tests.conftest import REPO, small_campaign


def test_plugin_example_runs(write_campaign) -> None:
    readme = (REPO / "README.md").read_text()
    section = readme[readme.index("## Adding a strategy plugin") :]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    namespace: dict = {}
    exec(compile(code, "README.md", "exec"), namespace)
    cls = namespace["LineSearch"]
    STRATEGIES.register(cls)
    try:
        # start 0.2 mm on -x of the hole: sliding along +x finds it
        data = small_campaign(trials=1, reference=None, strategies=[{"name": "line_search"}])
        task = plan(load_campaign(write_campaign(data)))[0]
        task = dataclasses.replace(task, initial_error={"x_mm": -0.2, "y_mm": 0.0})
        row = run_trial(task).row
        assert row["status"] == "ok" and row["success"], row["reason"]
    finally:
        STRATEGIES.reload()
