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
            assert (label == wanted).sum() > 1000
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
