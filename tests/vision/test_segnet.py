"""The learned segmentation net (paper 000, III-B.1) on synthetic frames: it learns, the same seed gives the same
weights bit for bit, the IoU is the standard one, and a saved model comes back only when its card vouches for it."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("equinox")

import jax

from pih.errors import MissingModel, ModelFileError
from pih.vision import segnet

H, W = segnet.IMAGE_SHAPE
SHAPE = segnet.NetShape(channels=(4, 8), classes=3)  # small: compiles and steps in milliseconds
# the paper's 1e-4 with momentum 0.99 needs a few hundred steps to get going; these few steps need a larger step
FAST = segnet.TrainSettings(learning_rate=0.02, momentum=0.9, epochs=3)


def frames(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Noisy grey frames, each with a bright rectangle (class 1) and a blue disc (class 2) at seeded places."""
    rng = np.random.default_rng(seed)
    labels = np.zeros((n, H, W), np.uint8)
    rows, cols = np.mgrid[:H, :W]
    for label in labels:
        top, left = rng.integers(10, H - 50), rng.integers(10, W - 70)
        label[top : top + rng.integers(20, 40), left : left + rng.integers(30, 60)] = 1
        centre_row, centre_col, radius = rng.integers(20, H - 20), rng.integers(20, W - 20), rng.integers(8, 18)
        label[(rows - centre_row) ** 2 + (cols - centre_col) ** 2 < radius**2] = 2
    colours = np.array([(90, 90, 90), (220, 210, 190), (40, 60, 160)], np.float64)
    images = colours[labels] + rng.normal(0, 12, (n, H, W, 3))
    return images.clip(0, 255).astype(np.uint8), labels


@pytest.fixture(scope="module")
def data() -> tuple[np.ndarray, np.ndarray]:
    return frames(6, seed=1)


@pytest.fixture(scope="module")
def trained(data) -> segnet.TrainResult:
    return segnet.train(*data, shape=SHAPE, settings=FAST, seed=7, validation=frames(2, seed=2))


def test_training_lowers_the_loss(trained) -> None:
    losses = trained.epoch_losses
    assert len(losses) == FAST.epochs
    assert losses[-1] < 0.7 * losses[0], losses
    assert trained.validation_loss is not None and np.isfinite(trained.validation_loss)
    assert 0.0 < trained.validation_iou <= 1.0


def test_the_same_seed_gives_the_same_parameters_bit_for_bit(data, trained) -> None:
    seen: list[tuple[int, int, float]] = []
    again = segnet.train(*data, shape=SHAPE, settings=FAST, seed=7, on_epoch=lambda *a: seen.append(a))
    leaves, again_leaves = jax.tree.leaves(trained.model), jax.tree.leaves(again.model)
    assert len(leaves) == len(again_leaves)
    assert all(np.array_equal(a, b) for a, b in zip(leaves, again_leaves, strict=True))
    assert again.epoch_losses == trained.epoch_losses
    assert [(epoch, total) for epoch, total, _ in seen] == [(1, 3), (2, 3), (3, 3)]
    assert [loss for _, _, loss in seen] == list(again.epoch_losses)


def test_the_input_mean_comes_from_the_training_frames_and_is_not_trained(data, trained) -> None:
    images, _ = data
    np.testing.assert_allclose(np.asarray(trained.model.mean), images.mean(axis=(0, 1, 2)) / 255.0, rtol=1e-6)


def test_predict_keeps_the_frame_size(trained, data) -> None:
    images, _ = data
    one = segnet.predict(trained.model, images[0])
    assert one.shape == (H, W) and one.dtype == np.uint8
    many = segnet.predict(trained.model, images[:2])
    assert many.shape == (2, H, W) and many.dtype == np.uint8
    np.testing.assert_array_equal(many[0], one)
    odd = segnet.predict(trained.model, images[:1, :21, :31])  # neither side a multiple of the pooling
    assert odd.shape == (1, 21, 31)
    assert set(np.unique(many)) <= {0, 1, 2}


def test_evaluate_scores_the_predictions(trained, data) -> None:
    images, labels = data
    loss, iou = segnet.evaluate(trained.model, images, labels)
    assert np.isfinite(loss) and loss > 0
    assert iou == pytest.approx(segnet.mean_iou(segnet.predict(trained.model, images), labels, 3))


def test_mean_iou_by_hand() -> None:
    pred = np.array([[1, 1], [0, 0]])
    true = np.array([[1, 0], [0, 0]])
    # class 0: 2 shared of 3 pixels either way; class 1: 1 of 2; class 2 appears nowhere and is left out
    assert segnet.mean_iou(pred, true, 2) == pytest.approx((2 / 3 + 1 / 2) / 2)
    assert segnet.mean_iou(pred, true, 3) == pytest.approx((2 / 3 + 1 / 2) / 2)
    assert segnet.mean_iou(true, true, 3) == 1.0
    # a class only predicted counts, with IoU 0
    assert segnet.mean_iou(np.array([2, 0]), np.array([0, 0]), 3) == pytest.approx((1 / 2 + 0) / 2)
    with pytest.raises(ValueError):
        segnet.mean_iou(pred, true + 2, 3)


def test_inputs_are_checked(data) -> None:
    images, labels = data
    with pytest.raises(ValueError, match="labels must be in"):
        segnet.train(images, labels + 3, shape=SHAPE, settings=FAST, seed=0)
    with pytest.raises(ValueError, match="uint8"):
        segnet.train(images.astype(np.float32), labels, shape=SHAPE, settings=FAST, seed=0)
    with pytest.raises(ValueError, match="uint8"):
        segnet.predict(None, images[0, :, :, 0])  # type: ignore[arg-type]
    with pytest.raises(ValueError):
        segnet.TrainSettings(momentum=1.0)
    with pytest.raises(ValueError):
        segnet.NetShape(channels=(8,))


def test_the_defaults_are_the_papers() -> None:
    settings = segnet.TrainSettings()
    assert (settings.learning_rate, settings.batch_size, settings.epochs) == (1e-4, 1, 50)
    assert (settings.momentum, settings.weight_decay) == (0.99, 5e-5)
    assert segnet.IMAGE_SHAPE == (150, 200)


def test_a_saved_model_loads_and_predicts_the_same(tmp_path: Path, trained, data) -> None:
    images, _ = data
    path = tmp_path / "models" / "segnet.eqx"
    segnet.save(path, trained.model, {"dataset": "synthetic", "seed": 7})
    card = json.loads(path.with_suffix(".json").read_text())
    assert card["kind"] == segnet.CARD_KIND and card["dataset"] == "synthetic"
    assert card["net"] == {"channels": [4, 8], "classes": 3}
    assert sorted(p.name for p in path.parent.iterdir()) == ["segnet.eqx", "segnet.json"]  # no temporary left
    model, loaded_card = segnet.load(path)
    assert loaded_card == card and model.shape == SHAPE
    np.testing.assert_array_equal(segnet.predict(model, images[:2]), segnet.predict(trained.model, images[:2]))
    assert segnet.load(path)[0] is model, "loaded once per process for one file content"
    with pytest.raises(ValueError, match="written by save"):
        segnet.save(path, trained.model, {"sha256": "mine"})


def test_a_changed_or_missing_file_is_refused(tmp_path: Path, trained) -> None:
    path = tmp_path / "segnet.eqx"
    with pytest.raises(MissingModel, match="not found"):
        segnet.load(path)
    segnet.save(path, trained.model, {})
    weights = bytearray(path.read_bytes())
    weights[-1] ^= 0xFF
    path.write_bytes(bytes(weights))
    with pytest.raises(ModelFileError, match="does not match its card") as refused:
        segnet.load(path)
    assert refused.value.path == path and not isinstance(refused.value, MissingModel)

    segnet.save(path, trained.model, {})
    card_file = path.with_suffix(".json")
    card = json.loads(card_file.read_text())
    card_file.write_text(json.dumps({**card, "kind": "pih.domain_classifier"}))
    with pytest.raises(ModelFileError, match="not a pih segmentation model card"):
        segnet.load(path)
    card_file.write_text("{not json")
    with pytest.raises(ModelFileError, match="corrupt model card"):
        segnet.load(path)
    card_file.write_text(json.dumps({**card, "net": {"channels": [4, 16], "classes": 3}}))
    with pytest.raises(ModelFileError, match="does not fit"):
        segnet.load(path)
    card_file.unlink()
    with pytest.raises(MissingModel, match=r"has no card segnet\.json"):
        segnet.load(path)


def test_the_benchmarks_time_a_step_and_a_frame(trained) -> None:
    assert 0 < segnet.time_per_step(SHAPE, FAST, n=2) < 5
    assert 0 < segnet.time_per_frame(trained.model, n=2) < 5
