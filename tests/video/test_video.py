"""Videos of trials (`pih.video`): a replay filmed through `pih run trial --video` and a campaign's traced trials
filmed through `video:`. The frames are counted and measured as ffmpeg reads them back, against the trial's
simulated time and the speed; the filmed trial's row is the recorded one, field by field; filming cannot hide a
change to the simulation from the rig's watch; a campaign without `video:` keeps its hash."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from pih.cli import app
from pih.config.campaign import VIDEO_FPS, VideoSpec
from pih.load import load_campaign
from pih.rows import differing_fields
from pih.run.plan import plan
from pih.run.runner import run_campaign
from pih.store import RunDirectory
from pih.trial import run_trial
from tests.conftest import REPO, small_campaign

runner = CliRunner()
SPIRAL = "Archimedes spiral"
CAR = "CaR [error at top]"


def expected_frames(time_s: float, speed: float) -> int:
    """One frame at t = 0 and one every speed / fps simulated seconds up to the trial's end."""
    return math.floor((time_s + 1e-9) * VIDEO_FPS / speed) + 1


def read_video(path: Path) -> tuple[dict, int]:
    """ffmpeg's metadata of an MP4 and the number of frames it decodes."""
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    frames = imageio_ffmpeg.read_frames(str(path))
    meta = next(frames)
    count = sum(1 for _ in frames)
    return meta, count


def assert_browser_mp4(meta: dict) -> None:
    assert meta["codec"] == "h264" and meta["pix_fmt"].startswith("yuv420p")
    assert meta["size"] == (640, 480) and meta["fps"] == VIDEO_FPS


def recorded_row(run: Path, trial: int, label: str) -> dict:
    rows = [json.loads(line) for line in (run / "trials.jsonl").read_text().splitlines()]
    return next(r for r in rows if r["trial"] == trial and r["strategy"] == label)


def replayed_row(stdout: str) -> dict:
    return json.loads(stdout[: stdout.rindex("}") + 1])


@pytest.fixture(scope="module")
def quickstart_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Trial 0 of the quickstart's spiral, run once (no report: the runner alone)."""
    run = tmp_path_factory.mktemp("quickstart") / "run"
    spec = load_campaign(REPO / "campaigns" / "quickstart.yaml", trials=1, configs=REPO / "configs")
    run_campaign(spec, RunDirectory(run), jobs=1, strategies=[SPIRAL])
    return run


@pytest.mark.slow  # runs and films trials (seconds)
def test_quickstart_replay_films_its_trial_at_the_speed_asked_and_keeps_its_row(quickstart_run, tmp_path) -> None:
    pytest.importorskip("imageio_ffmpeg")
    video = tmp_path / "trial-0.mp4"
    args = ["run", "trial", str(quickstart_run), "--trial", "0", "--strategy", SPIRAL, "--video", str(video)]
    result = runner.invoke(app, [*args, "--speed", "0.5", "--camera", "side"])
    assert result.exit_code == 0, result.output
    assert "replay identical to the recorded row" in result.stderr
    row = replayed_row(result.stdout)
    assert differing_fields(recorded_row(quickstart_run, 0, SPIRAL), row) == []
    meta, count = read_video(video)
    assert_browser_mp4(meta)
    assert count == expected_frames(row["time_s"], 0.5) > 2 * row["time_s"] * VIDEO_FPS  # twice the frames: slowed
    assert f"video: {video} ({count} frames" in result.stderr
    assert not (quickstart_run / "videos").exists()  # --video names its file; the run directory is untouched


@pytest.mark.slow  # runs and films trials (seconds)
def test_filming_never_changes_a_row_field_by_field(quickstart_run) -> None:
    pytest.importorskip("imageio_ffmpeg")
    task = plan(load_campaign(REPO / "campaigns" / "quickstart.yaml", trials=1), strategies=[SPIRAL])[0]
    plain = run_trial(task)
    filmed = run_trial(dataclasses.replace(task, video=VideoSpec(speed=2.0)))
    assert differing_fields(plain.row, filmed.row) == []
    assert differing_fields(recorded_row(quickstart_run, 0, SPIRAL), filmed.row) == []
    (video,) = [a for a in filmed.artifacts if a.folder == "videos"]
    assert video.name == "trial-0-Archimedes_spiral.mp4" and video.data[4:8] == b"ftyp"
    assert not [a for a in plain.artifacts if a.folder == "videos"]


@pytest.mark.slow  # the CaR scene steps at 0.1 ms: its trial and its replay take about 15 s together
def test_car_trial_of_paper_001_renders_and_replays_identically(tmp_path) -> None:
    pytest.importorskip("imageio_ffmpeg")
    run = tmp_path / "run"
    spec = load_campaign(REPO / "campaigns" / "car_vertical.yaml", trials=1)
    run_campaign(spec, RunDirectory(run), jobs=1, strategies=[CAR])
    video = tmp_path / "car.mp4"
    result = runner.invoke(app, ["run", "trial", str(run), "--trial", "0", "--strategy", CAR, "--video", str(video)])
    assert result.exit_code == 0, result.output
    row = replayed_row(result.stdout)
    assert differing_fields(recorded_row(run, 0, CAR), row) == []
    meta, count = read_video(video)
    assert_browser_mp4(meta)
    assert count == expected_frames(row["time_s"], 1.0) and count > 30


@pytest.mark.slow  # runs and films trials (seconds)
def test_an_unknown_camera_is_exit_2_naming_the_cameras(quickstart_run, tmp_path) -> None:
    args = ["run", "trial", str(quickstart_run), "--trial", "0", "--strategy", SPIRAL]
    result = runner.invoke(app, [*args, "--video", str(tmp_path / "v.mp4"), "--camera", "ceiling"])
    if result.exit_code == 2 and "imageio-ffmpeg" in result.stderr:
        pytest.skip("the video extra is not installed")
    assert result.exit_code == 2
    assert "'ceiling'" in result.stderr and "contact (the default), rim, side, wide" in result.stderr
    assert not (tmp_path / "v.mp4").exists()
    result = runner.invoke(app, [*args, "--camera", "side"])  # without --video
    assert result.exit_code == 2 and "--video" in result.stderr
    result = runner.invoke(app, [*args, "--video", str(tmp_path / "v.avi")])
    assert result.exit_code == 2 and ".mp4" in result.stderr


@pytest.mark.slow  # runs and films trials (seconds)
def test_the_model_s_own_cameras_can_film_the_square_stage(write_campaign) -> None:
    from pih.trial import scene_for
    from pih.video.cameras import choose_camera, model_cameras

    data = yaml.safe_load((REPO / "campaigns" / "regression" / "regression_square.yaml").read_text())
    data.update(strategies=["square_blind"], expect=None)  # the blind search: no vision extra needed
    scenario = load_campaign(write_campaign({k: v for k, v in data.items() if v is not None})).scenario
    model = scene_for(scenario).model
    assert {"end_camera", "bottom_camera"} <= set(model_cameras(model))
    assert choose_camera("end_camera", scenario, model, what="--camera") == "end_camera"
    from pih.errors import InputError

    with pytest.raises(InputError, match=r"the model's: .*end_camera"):
        choose_camera("ceiling", scenario, model, what="--camera")


@pytest.mark.slow  # runs and films trials (seconds)
def test_a_missing_encoder_is_exit_2_naming_the_extra(quickstart_run, tmp_path, monkeypatch, write_campaign) -> None:
    monkeypatch.setattr("pih.video.encoder_installed", lambda: False)
    args = ["run", "trial", str(quickstart_run), "--trial", "0", "--strategy", SPIRAL]
    result = runner.invoke(app, [*args, "--video", str(tmp_path / "v.mp4")])
    assert result.exit_code == 2 and "imageio-ffmpeg" in result.stderr and ".[video]" in result.stderr
    path = write_campaign(small_campaign(trials=1, trace_trials=[0], video=True))
    out = tmp_path / "run"
    result = runner.invoke(app, ["run", "campaign", str(path), "--out", str(out), "--jobs", "1"])
    assert result.exit_code == 2 and "video:" in result.stderr and ".[video]" in result.stderr
    assert not out.exists()  # nothing written


@pytest.mark.slow  # runs and films trials (seconds)
def test_a_campaign_films_its_traced_trials_into_the_run_directory(write_campaign, tmp_path) -> None:
    pytest.importorskip("imageio_ffmpeg")
    data = small_campaign(trials=2, trace_trials=[1], video={"speed": 2.0, "camera": "contact"})
    path = write_campaign(data)
    assert runner.invoke(app, ["validate", str(path)]).exit_code == 0
    out = tmp_path / "run"
    run_campaign(load_campaign(path), RunDirectory(out), jobs=1)
    assert sorted(p.name for p in (out / "videos").iterdir()) == ["trial-1-Archimedes_spiral.mp4"]
    assert (out / "traces" / "trial-1-Archimedes_spiral.csv").is_file()
    meta, count = read_video(out / "videos" / "trial-1-Archimedes_spiral.mp4")
    assert_browser_mp4(meta)
    assert count == expected_frames(recorded_row(out, 1, SPIRAL)["time_s"], 2.0)
    plain = tmp_path / "plain"  # the same campaign without the video: the same rows
    run_campaign(load_campaign(write_campaign(small_campaign(trials=2, trace_trials=[1]), "plain.yaml")),
                 RunDirectory(plain), jobs=1)  # fmt: skip
    for trial in (0, 1):
        assert differing_fields(recorded_row(plain, trial, SPIRAL), recorded_row(out, trial, SPIRAL)) == []


def test_video_false_or_absent_keeps_the_campaign_hash(write_campaign) -> None:
    quickstart = load_campaign(REPO / "campaigns" / "quickstart.yaml")
    assert "video" not in quickstart.model_dump(mode="json")
    data = yaml.safe_load((REPO / "campaigns" / "quickstart.yaml").read_text())
    off = load_campaign(write_campaign({**data, "video": False}, "off.yaml"))
    assert off.content_hash() == quickstart.content_hash()
    pytest.importorskip("imageio_ffmpeg")  # a campaign that films needs the encoder to load (as pih validate says)
    on = load_campaign(write_campaign({**data, "trace_trials": [0], "video": True}, "on.yaml"))
    traced = load_campaign(write_campaign({**data, "trace_trials": [0]}, "traced.yaml"))
    assert on.content_hash() != traced.content_hash() and on.video_spec() == VideoSpec()


@pytest.mark.parametrize(
    ("video", "said"),
    [
        ({"speed": 0.0001}, "at most 36,000"),
        ({"speed": 0}, "speed"),
        ({"fps": 60}, "fps"),
        ({"camera": ""}, "camera"),
    ],
)
def test_bad_video_keys_are_exit_2(write_campaign, video: dict, said: str) -> None:
    path = write_campaign(small_campaign(trials=1, trace_trials=[0], video=video))
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2 and said in result.stderr


def test_a_video_needs_traced_trials(write_campaign) -> None:
    result = runner.invoke(app, ["validate", str(write_campaign(small_campaign(trials=1, video=True)))])
    assert result.exit_code == 2 and "trace_trials" in result.stderr


def test_an_unknown_campaign_camera_is_refused_before_anything_is_written(write_campaign, tmp_path) -> None:
    pytest.importorskip("imageio_ffmpeg")
    from pih.config.campaign import VideoSpec
    from pih.errors import InputError

    path = write_campaign(small_campaign(trials=1, trace_trials=[0], video={"camera": "ceiling"}))
    with pytest.raises(InputError, match=r"\.yaml:\d+: video\.camera: 'ceiling'.*contact \(the default\)"):
        load_campaign(path)  # pih validate and pih run say it, with the line
    spec = load_campaign(write_campaign(small_campaign(trials=1, trace_trials=[0], video=True)))
    spec = spec.model_copy(update={"video": VideoSpec(camera="ceiling")})
    with pytest.raises(InputError, match=r"video\.camera: 'ceiling'.*contact \(the default\)"):
        run_campaign(spec, RunDirectory(tmp_path / "run"), jobs=1)  # and the runner, for a spec made in code
    assert not (tmp_path / "run").exists()


@pytest.mark.slow  # runs and films trials (seconds)
def test_filming_cannot_hide_a_change_to_the_simulation_from_the_watch(monkeypatch) -> None:
    from pih.video.capture import FrameRecorder

    take = FrameRecorder._take

    def nudging(self, now: float) -> None:  # an observer that writes: what the watch must still catch
        take(self, now)
        if len(self.snapshots) == 3:
            self.rig.data.qpos[0] += 1e-4

    monkeypatch.setattr(FrameRecorder, "_take", nudging)
    monkeypatch.setattr("pih.trial._video", lambda *args: None)  # the row alone: no rendering
    task = plan(load_campaign(REPO / "campaigns" / "quickstart.yaml", trials=1), strategies=[SPIRAL])[0]
    result = run_trial(dataclasses.replace(task, video=VideoSpec()))
    assert result.row["status"] == "error" and "the simulation's state was changed" in result.row["reason"]
    assert "(qpos differ" in result.row["reason"]
