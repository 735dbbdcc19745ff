"""What starting a campaign's run takes, for every command that starts one (`pih run campaign`, `pih check`):
its default run directory, its manifest and the scene's XML."""

from __future__ import annotations

import datetime as dt
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from pih.config import CampaignSpec


def default_run_dir(spec: CampaignSpec) -> Path:
    """results/<campaign>/<time>-<hash>, under the current directory; `-2`, `-3`, ... after it when a run started
    in the same second already has that name."""
    stamp = dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    base = Path("results") / spec.name / f"{stamp}-{spec.content_hash()[:8]}"
    candidates = (base.with_name(f"{base.name}-{n}") if n > 1 else base for n in range(1, 1000))
    return next((c for c in candidates if not c.exists()), base)


def new_run_files(
    spec: CampaignSpec,
    path: Path,
    *,
    configs: Path | None,
    models: Path | None,
    selected: list[str] | None = None,
) -> tuple[dict[str, Any], str]:
    """A new run's manifest and scene XML, for the campaign `spec` loaded from `path`."""
    from pih.config.source import read_yaml
    from pih.load import arm_records, model_digests, project_of
    from pih.run.provenance import new_manifest
    from pih.trial import scene_for

    file_trials = (read_yaml(path)[0] or {}).get("trials", spec.trials)
    manifest = new_manifest(spec, campaign_file=str(path), arms=arm_records(spec),
                            project=project_of(path, configs=configs, models=models), file_trials=file_trials,
                            selected=selected, model_files=model_digests(spec))  # fmt: skip
    return manifest, scene_for(spec.scenario).spec.to_xml()
