"""Paper 002's joint power by every definition it could have used (it states none), side by side, and Fig. 6's
reading (torque unchanged, velocity down) checked against the simulated RMS torque and velocity.

Each definition's uni-to-bi change is paired (the same trial is the same start) with the bootstrap interval of
`layered_tables.power_change`; the paper's figures are printed beside and feed nothing.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from pih.report.cells import num
from pih.report.frames import column, ok_rows
from pih.report.papers.layered_tables import ARMS, change_cell, paper_power_change, power_change, signed_pct
from pih.report.table import Block, Table

FIELD = "joint_power_by_definition_w"  # the dual-arm robot's row field: {definition: {task, assist, total}}
DEFINITIONS = {
    "abs_sum": "mean Σ_i abs(τ_i q̇_i) (pih's headline joint power)",
    "net": "mean abs(Σ_i τ_i q̇_i) (net mechanical power)",
    "positive": "mean Σ_i max(τ_i q̇_i, 0) (positive power only, none regenerated)",
    "rms_product": "Σ_i RMS τ_i · RMS q̇_i (Fig. 6's two quantities)",
}
BIAS_REMOVED = "_bias_removed"


def _paired(uni: pd.DataFrame, bi: pd.DataFrame, values: Any) -> pd.DataFrame:
    """Columns `<uni|bi>_<task|assist|total>` per trial status ok in both arms, from `values(ok rows, arm)`."""

    def frame(group: pd.DataFrame, prefix: str) -> pd.DataFrame:
        ok = ok_rows(group)
        data = {f"{prefix}_{arm}": np.asarray(values(ok, arm), dtype=float) for arm in (*ARMS, "total")}
        return pd.DataFrame(data).set_axis(ok["trial"].astype(int).to_numpy()).loc[lambda f: ~f.index.duplicated()]

    return frame(uni, "uni").join(frame(bi, "bi"), how="inner").sort_index().dropna()


def _definition(name: str) -> Any:
    return lambda ok, arm: column(ok, f"{FIELD}.{name}.{arm}").to_numpy(dtype=float)


def _rms_sum(quantity: str) -> Any:
    """Σ_i of an RMS list field per trial (`rms_torque`, `rms_velocity`), per arm and over both arms."""

    def values(ok: pd.DataFrame, arm: str) -> np.ndarray:
        arms = ARMS if arm == "total" else (arm,)
        sums = np.zeros(len(ok))
        for one in arms:
            field = f"{quantity}_{one}_{'nm' if quantity == 'rms_torque' else 'rad_s'}"
            lists = ok[field] if field in ok else pd.Series([None] * len(ok))  # lists: not column()'s numbers
            sums += np.array([np.sum(v) if isinstance(v, list) else np.nan for v in lists], dtype=float)
        return sums

    return values


def power_definitions_blocks(uni: tuple[str, pd.DataFrame], bi: tuple[str, pd.DataFrame],
                             reference: Mapping[str, Any]) -> list[Block]:  # fmt: skip
    """Every definition's uni and bi totals and their paired change beside the paper's, then Fig. 6's reading."""
    (uni_label, uni_group), (bi_label, bi_group) = uni, bi
    if f"{FIELD}.abs_sum.total" not in uni_group or f"{FIELD}.abs_sum.total" not in bi_group:
        return []  # rows from before the definitions were recorded
    strategies = reference.get("strategies", {})
    paper = paper_power_change(strategies.get(uni_label, {}), strategies.get(bi_label, {}), reference.get("table", {}))
    rows, trials = [], 0
    for base, meaning in DEFINITIONS.items():
        for name, text in ((base, meaning), (base + BIAS_REMOVED, f"{meaning}, bias torque removed")):
            paired = _paired(uni_group, bi_group, _definition(name))
            change = power_change(paired)
            trials = max(trials, change["trials"])
            if not change["trials"]:
                continue
            cells = [change_cell(change, k) for k in ("change", "task_own", "assist_own")]
            rows.append([text, num(float(paired["uni_total"].mean())), num(float(paired["bi_total"].mean())), *cells])
    if not rows:
        return []
    totals = [(strategies.get(x, {}).get("values") or {}).get("joint_power_total_w") for x in (uni_label, bi_label)]
    changes = [signed_pct(paper[k]) for k in ("change", "task_own", "assist_own")]
    rows.append(["the paper's (Table I)", *("–" if t is None else num(float(t)) for t in totals), *changes])
    title = f"Joint power by definition (paper 002 states none): {bi_label} against {uni_label}"
    header = ["definition (over the search)", f"{uni_label} total (J/s)", f"{bi_label} total (J/s)",
              "change (95 % CI)", "task arm's own", "assist arm's own"]  # fmt: skip
    notes = [
        f"Over the trials status ok in both arms (up to {trials}); changes are mean {bi_label} / mean {uni_label} − 1",
        "with a 95 % percentile bootstrap over trials. The bias torque is the controller's gravity and Coriolis",
        "compensation (the arms move slowly, so it is gravity's): with it removed, τ is what moves and presses the",
        "parts. The paper's totals and changes are from its Table I; which definition it used is not stated.",
    ]
    blocks: list[Block] = [Table(f"layered-power-definitions {bi_label} {uni_label}", header, rows, title=title,
                                 notes=notes)]  # fmt: skip
    return blocks + _fig6_reading(uni_group, bi_group, uni_label, bi_label)


def _fig6_reading(uni: pd.DataFrame, bi: pd.DataFrame, uni_label: str, bi_label: str) -> list[Block]:
    """The paper reads Fig. 6 as the joint torques unchanged and the velocities down from uni to bi: the simulated
    changes of Σ RMS τ and Σ RMS q̇, per arm, say whether the simulation reads the same."""
    torque = power_change(_paired(uni, bi, _rms_sum("rms_torque")))
    velocity = power_change(_paired(uni, bi, _rms_sum("rms_velocity")))
    if not torque["trials"] or not velocity["trials"]:
        return []
    parts = [f"the {arm} arm's Σ RMS τ {change_cell(torque, f'{arm}_own')} and Σ RMS q̇ "
             f"{change_cell(velocity, f'{arm}_own')}" for arm in ARMS]  # fmt: skip
    return ["", f"Fig. 6's reading (paper 002, V-C: torque unchanged, velocity down): from {uni_label} to {bi_label}, "
            f"{'; '.join(parts)} (paired, 95 % bootstrap intervals)."]  # fmt: skip
