"""The segmentation net's training set-up: frames labelled by MuJoCo's segmentation, and the card."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("cv2")  # before the import below, which needs it: without the vision extra, skip

from pih.vision.segmenters import CLASSES


def test_frames_are_labelled_by_the_camera_they_come_from(tiny_segnet) -> None:
    if tiny_segnet is None:
        pytest.skip("the vision extra is not installed")
    from pih.learn.segmentation import render_frames

    spec, _ = tiny_segnet
    frames = render_frames(spec, 4, stream=0)
    assert frames.images.shape == (4, 150, 200, 3) and frames.labels.shape == (4, 150, 200)
    for camera, label in zip(frames.cameras, frames.labels, strict=True):
        wanted = CLASSES[spec.frames.cameras[camera]]
        assert set(np.unique(label)) <= {0, wanted}
        if camera == "end_camera":  # the end camera always sees the key's top face
            assert (label == wanted).sum() > 400  # its 72 mm² at 0.37 mm per pixel: about 520
    again = render_frames(spec, 4, stream=0)
    assert np.array_equal(frames.images, again.images)  # deterministic from the file's seed
    other = render_frames(spec, 4, stream=1)
    assert not np.array_equal(frames.images, other.images)  # the held-out stream is another draw


def test_the_card_says_what_was_trained_and_how_well(tiny_segnet) -> None:
    if tiny_segnet is None:
        pytest.skip("the vision extra is not installed")
    from pih.config import spec_hash
    from pih.vision.segnet_card import file_hash

    spec, net = tiny_segnet
    card = net.card
    assert card["sha256"] == file_hash(net.path)
    assert card["scenario_hash"] == spec_hash(spec.scenario)
    assert card["dataset"]["seed"] == spec.seed and card["dataset"]["train_images"] == 6
    assert card["dataset"]["test_images"] == 4 and card["dataset"]["image_size"] == [150, 200, 3]
    assert sum(card["dataset"]["lights"].values()) == 6
    assert card["settings"]["learning_rate"] == 1e-4 and card["settings"]["momentum"] == 0.99
    assert len(card["epoch_losses"]) == 1
    assert card["test_loss"] > 0.0 and 0.0 <= card["test_mean_iou"] <= 1.0


def test_a_near_range_below_the_deflections_low_end_is_exit_2_naming_the_file_and_key(tmp_path) -> None:
    import yaml
    from typer.testing import CliRunner

    from pih.cli import app
    from tests.conftest import REPO

    training = yaml.safe_load((REPO / "configs" / "training" / "huang_square.yaml").read_text())
    training["frames"]["deflection_deg"] = [5.0, 90.0]  # the near frames' 3° would lie under the 5° low end
    path = tmp_path / "bad_square.yaml"
    path.write_text(yaml.safe_dump(training, sort_keys=False))
    result = CliRunner().invoke(app, ["train", str(path), "--models", str(tmp_path / "models")])
    assert result.exit_code == 2, result.output
    assert "bad_square.yaml" in result.output and "near_max_deg" in result.output and "3.0" in result.output
    assert "Traceback" not in result.output and not (tmp_path / "models").exists()
