"""The learned segmentation of paper 000 (III-B.1, "ISSbDL"): a small encoder-decoder trained per pixel.

The paper's net has an encoder of convolutions and pooling that shrinks the feature map, and a decoder of
convolutions, upsampling and a classifier that recovers it, fusing the encoder's features, with input and output
of the same size. Here that is a small U-Net: a full-resolution stem, then per level a 2x2 max pool and two 3x3
convolutions; back up, each level is a 1x1 channel reduction, a nearest 2x upsampling, the encoder's feature map of
that level added (LinkNet's fusion) and a 3x3 convolution, except at full resolution, where the stem's map is
concatenated instead and a 1x1 classifier reads both. On two CPU cores, concatenating below full resolution made
a training step about 1.5 times as long, and a 3x3 convolution at full resolution about twice. Frames whose sides
are not a multiple of 2**(levels - 1) (150 rows for the default three levels) are padded inside the net and the
logits cropped back.

Training uses the paper's settings: SGD with momentum 0.99, learning rate 1e-4, L2 weight 5e-5, batch 1, 50
epochs, on [200, 150, 3] frames. jax, equinox and optax are the `vision` extra; import this module only when a
learned segmentation is used.
"""

from __future__ import annotations

import functools
import itertools
import json
import math
import os
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import optax

from pih.errors import ModelFileError
from pih.vision.segnet_card import CARD_KIND, card_path, file_hash, read_card

IMAGE_SHAPE = (150, 200)  # rows, columns: the paper's [200, 150, 3] frames
_RESERVED = ("kind", "net", "sha256")

EpochProgress = Callable[[int, int, float], None]  # (epoch from 1, epochs, mean training loss)


@dataclass(frozen=True)
class NetShape:
    """The architecture: feature channels per level (full resolution first) and the number of classes."""

    channels: tuple[int, ...] = (16, 32, 64)
    classes: int = 3

    def __post_init__(self) -> None:
        if len(self.channels) < 2 or any(c < 1 for c in self.channels):
            raise ValueError(f"channels needs two or more positive counts, got {self.channels}")
        if not 2 <= self.classes <= 256:
            raise ValueError(f"classes must be in 2..256 (labels are uint8), got {self.classes}")

    @property
    def multiple(self) -> int:
        """Frame sides are padded to a multiple of this inside the net, so every pooling halves exactly."""
        return 2 ** (len(self.channels) - 1)


@dataclass(frozen=True)
class TrainSettings:
    """Training settings; the defaults are the paper's (000, III-B.1)."""

    learning_rate: float = 1e-4
    batch_size: int = 1
    epochs: int = 50
    momentum: float = 0.99
    weight_decay: float = 5e-5

    def __post_init__(self) -> None:
        if self.learning_rate <= 0 or self.batch_size < 1 or self.epochs < 1:
            raise ValueError(f"learning rate, batch size and epochs must be positive: {self}")
        if not 0 <= self.momentum < 1 or self.weight_decay < 0:
            raise ValueError(f"momentum must be in [0, 1) and weight decay non-negative: {self}")


def _conv(in_channels: int, out_channels: int, size: int, noise: np.ndarray, gain: float = 2.0) -> eqx.nn.Conv2d:
    """A same-size convolution, its weights `noise` (standard normal) scaled to He's variance and its bias zero.

    The layers feed ReLUs, and equinox's default (PyTorch's uniform) init shrinks the signal about 2.4x a layer,
    which slows plain SGD down. The layer is built abstractly and filled from numpy: initialising each layer
    with jax ops compiles every op for every layer shape, which took 11 s on two cores.
    """
    conv = eqx.filter_eval_shape(
        lambda: eqx.nn.Conv2d(in_channels, out_channels, size, padding=size // 2, key=jax.random.PRNGKey(0))
    )
    weight = noise.reshape(conv.weight.shape) * np.float32(math.sqrt(gain / (in_channels * size * size)))
    bias = np.zeros(conv.bias.shape, np.float32)
    return eqx.tree_at(lambda c: (c.weight, c.bias), conv, (jnp.asarray(weight), jnp.asarray(bias)))


def _upsample(x: jax.Array) -> jax.Array:
    """Nearest 2x upsampling of a (C, H, W) map (a broadcast: its gradient is far cheaper than a resize's)."""
    c, h, w = x.shape
    return jnp.broadcast_to(x[:, :, None, :, None], (c, h, 2, w, 2)).reshape(c, 2 * h, 2 * w)


_POOL = eqx.nn.MaxPool2d(2, 2)


class SegNet(eqx.Module):
    """The encoder-decoder: one uint8 RGB frame (H, W, 3) to per-pixel class logits (H, W, classes)."""

    shape: NetShape = eqx.field(static=True)
    mean: jax.Array  # per-channel input mean in [0, 1], taken from the training frames and not trained
    stem: eqx.nn.Conv2d
    encoder: tuple[tuple[eqx.nn.Conv2d, eqx.nn.Conv2d], ...]
    reducers: tuple[eqx.nn.Conv2d, ...]  # deepest first, one per upsampling
    decoder: tuple[eqx.nn.Conv2d, ...]  # deepest first, one per level below full resolution
    classifier: eqx.nn.Conv2d

    def __init__(self, shape: NetShape, *, key: jax.Array) -> None:
        channels = shape.channels
        deepest_first = range(len(channels) - 2, -1, -1)
        layers = [
            (3, channels[0], 3),
            *((a, b, 3) for a, b in itertools.pairwise(channels)),
            *((b, b, 3) for b in channels[1:]),
            *((channels[i + 1], channels[i], 1) for i in deepest_first),
            *((channels[i], channels[i], 3) for i in deepest_first if i > 0),
            (2 * channels[0], shape.classes, 1),
        ]
        sizes = [i * o * k * k for i, o, k in layers]
        noise = np.split(np.asarray(jax.random.normal(key, (sum(sizes),))), np.cumsum(sizes)[:-1])
        convs = [_conv(*layer, weights) for layer, weights in zip(layers[:-1], noise[:-1], strict=True)]
        self.shape = shape
        self.mean = jnp.asarray(np.full(3, 0.5, np.float32))
        self.stem = convs[0]
        levels = len(channels) - 1
        self.encoder = tuple(zip(convs[1 : 1 + levels], convs[1 + levels : 1 + 2 * levels], strict=True))
        self.reducers = tuple(convs[1 + 2 * levels : 1 + 3 * levels])
        self.decoder = tuple(convs[1 + 3 * levels :])
        self.classifier = _conv(*layers[-1], noise[-1], gain=1.0)  # logits: no ReLU follows

    def __call__(self, image: jax.Array) -> jax.Array:
        height, width, _ = image.shape
        x = jnp.moveaxis(image.astype(jnp.float32) / 255.0 - self.mean, -1, 0)
        m = self.shape.multiple
        x = jnp.pad(x, ((0, 0), (0, -height % m), (0, -width % m)))  # zero is the mean colour after centring
        x = jax.nn.relu(self.stem(x))
        skips = [x]
        for first, second in self.encoder:
            x = jax.nn.relu(second(jax.nn.relu(first(_POOL(x)))))
            skips.append(x)
        for decoder, reducer, skip in zip(self.decoder, self.reducers, skips[-2::-1], strict=False):
            x = jax.nn.relu(decoder(_upsample(reducer(x)) + skip))
        x = jnp.concatenate([_upsample(self.reducers[-1](x)), skips[0]])
        return jnp.moveaxis(self.classifier(x)[:, :height, :width], 0, -1)


def _trainable(model: SegNet) -> Any:
    """Filter spec of the trained leaves: every float array but the input mean."""
    spec = jax.tree.map(eqx.is_inexact_array, model)
    return eqx.tree_at(lambda m: m.mean, spec, replace=False)


def _optimiser(settings: TrainSettings) -> optax.GradientTransformation:
    """SGD with momentum, the L2 weight added to the gradient before the momentum trace.

    The paper's names ("momentum", "weight" 5e-5, learning rate 1e-4) are those of MATLAB's `sgdm` training
    options, whose L2 regularisation is applied this way, and to weights only (a bias's L2 factor is 0 there).
    """
    return optax.chain(
        optax.add_decayed_weights(settings.weight_decay, mask=lambda p: jax.tree.map(lambda x: x.ndim > 1, p)),
        optax.sgd(settings.learning_rate, momentum=settings.momentum),
    )


def _cross_entropy(logits: jax.Array, labels: jax.Array) -> jax.Array:
    """Per-pixel softmax cross-entropy, mean over every pixel."""
    return optax.softmax_cross_entropy_with_integer_labels(logits, labels.astype(jnp.int32)).mean()


class _Trainer:
    """The optimiser's state and the jitted step, shared by `train` and `time_per_step`."""

    def __init__(self, model: SegNet, settings: TrainSettings) -> None:
        self.params, self.static = eqx.partition(model, _trainable(model))
        optimiser = _optimiser(settings)
        self.opt_state = optimiser.init(self.params)
        static = self.static

        def loss_fn(params: Any, images: jax.Array, labels: jax.Array) -> jax.Array:
            return _cross_entropy(jax.vmap(eqx.combine(params, static))(images), labels)

        # plain jax.jit: the arguments are already arrays (and Nones), and eqx.filter_jit's per-call partitioning
        # of them cost 2 to 3 ms of a 40 ms step
        @functools.partial(jax.jit, donate_argnums=(0, 1))
        def step(params: Any, opt_state: Any, images: jax.Array, labels: jax.Array) -> tuple[Any, Any, jax.Array]:
            loss, grads = jax.value_and_grad(loss_fn)(params, images, labels)
            updates, opt_state = optimiser.update(grads, opt_state, params)
            return optax.apply_updates(params, updates), opt_state, loss

        self._step = step

    def step(self, images: np.ndarray, labels: np.ndarray) -> jax.Array:
        """One update on a batch; returns its loss (not waited for)."""
        self.params, self.opt_state, loss = self._step(self.params, self.opt_state, images, labels)
        return loss

    @property
    def model(self) -> SegNet:
        return eqx.combine(self.params, self.static)


@dataclass(frozen=True)
class TrainResult:
    model: SegNet
    epoch_losses: tuple[float, ...]  # mean training loss of each epoch, over its frames
    validation_loss: float | None = None  # of the final model, when validation frames were given
    validation_iou: float | None = None


def _check_frames(images: np.ndarray, labels: np.ndarray, classes: int) -> tuple[np.ndarray, np.ndarray]:
    """uint8 frames (N, H, W, 3) and uint8 labels (N, H, W) below `classes`, or ValueError saying what is wrong."""
    images = np.asarray(images)
    if images.dtype != np.uint8 or images.ndim != 4 or images.shape[-1] != 3 or len(images) == 0:
        raise ValueError(f"images must be uint8 (N, H, W, 3) with N > 0, got {images.dtype} {images.shape}")
    labels = np.asarray(labels)
    if labels.shape != images.shape[:3] or not np.issubdtype(labels.dtype, np.integer):
        raise ValueError(f"labels must be integers of shape {images.shape[:3]}, got {labels.dtype} {labels.shape}")
    if labels.min() < 0 or labels.max() >= classes:
        raise ValueError(f"labels must be in 0..{classes - 1}, got {labels.min()}..{labels.max()}")
    return images, labels.astype(np.uint8)


def train(
    images: np.ndarray,
    labels: np.ndarray,
    *,
    shape: NetShape,
    settings: TrainSettings,
    seed: int,
    on_epoch: EpochProgress | None = None,
    validation: tuple[np.ndarray, np.ndarray] | None = None,
) -> TrainResult:
    """Train a fresh net on uint8 frames (N, H, W, 3) and their per-pixel class labels (N, H, W).

    The seed fixes the initial weights (jax.random.PRNGKey(seed)) and each epoch's shuffle
    (numpy's default_rng((seed, epoch))), so the same call gives the same parameters bit for bit.
    """
    images, labels = _check_frames(images, labels, shape.classes)
    if validation is not None:
        validation = _check_frames(*validation, shape.classes)
    model = SegNet(shape, key=jax.random.PRNGKey(seed))
    model = eqx.tree_at(lambda m: m.mean, model, jnp.asarray(images.mean(axis=(0, 1, 2)) / 255.0, jnp.float32))
    trainer = _Trainer(model, settings)
    epoch_losses = []
    for epoch in range(settings.epochs):
        order = np.random.default_rng((seed, epoch)).permutation(len(images))
        batches = [order[i : i + settings.batch_size] for i in range(0, len(order), settings.batch_size)]
        losses = [trainer.step(images[batch], labels[batch]) for batch in batches]
        epoch_losses.append(sum(float(loss) * len(b) for loss, b in zip(losses, batches, strict=True)) / len(order))
        if on_epoch is not None:
            on_epoch(epoch + 1, settings.epochs, epoch_losses[-1])
    model = trainer.model
    if validation is None:
        return TrainResult(model, tuple(epoch_losses))
    loss, iou = evaluate(model, *validation)
    return TrainResult(model, tuple(epoch_losses), loss, iou)


@eqx.filter_jit
def _predict_frame(model: SegNet, image: jax.Array) -> jax.Array:
    return jnp.argmax(model(image), axis=-1).astype(jnp.uint8)


@eqx.filter_jit
def _evaluate_frame(model: SegNet, image: jax.Array, label: jax.Array) -> tuple[jax.Array, jax.Array]:
    logits = model(image)
    return _cross_entropy(logits, label), jnp.argmax(logits, axis=-1).astype(jnp.uint8)


def predict(model: SegNet, images: np.ndarray) -> np.ndarray:
    """Per-pixel class labels, uint8 (N, H, W) for frames (N, H, W, 3) or (H, W) for one frame (H, W, 3)."""
    images = np.asarray(images)
    if images.dtype != np.uint8 or images.ndim not in (3, 4) or images.shape[-1] != 3:
        raise ValueError(f"images must be uint8 (H, W, 3) or (N, H, W, 3), got {images.dtype} {images.shape}")
    if images.ndim == 3:
        return np.asarray(_predict_frame(model, images))
    if len(images) == 0:
        return np.zeros(images.shape[:3], np.uint8)
    # a frame at a time: one compilation per frame size, and memory that does not grow with N
    return np.stack([np.asarray(_predict_frame(model, image)) for image in images]).reshape(images.shape[:3])


def mean_iou(pred_labels: np.ndarray, true_labels: np.ndarray, classes: int) -> float:
    """Mean over classes of |P∩T| / |P∪T|, over the classes that appear in the truth or the prediction."""
    pred = np.asarray(pred_labels).ravel().astype(np.int64)
    true = np.asarray(true_labels).ravel().astype(np.int64)
    if pred.shape != true.shape or pred.size == 0:
        raise ValueError(f"need label arrays of one non-zero size, got {pred.size} and {true.size}")
    if min(pred.min(), true.min()) < 0 or max(pred.max(), true.max()) >= classes:
        raise ValueError(f"labels must be in 0..{classes - 1}")
    confusion = np.bincount(true * classes + pred, minlength=classes * classes).reshape(classes, classes)
    intersection = np.diag(confusion)
    union = confusion.sum(axis=0) + confusion.sum(axis=1) - intersection
    present = union > 0
    return float(np.mean(intersection[present] / union[present]))


def evaluate(model: SegNet, images: np.ndarray, labels: np.ndarray) -> tuple[float, float]:
    """Mean per-pixel cross-entropy over the frames, and the mean IoU of their pixels taken together."""
    images, labels = _check_frames(images, labels, model.shape.classes)
    results = [_evaluate_frame(model, image, label) for image, label in zip(images, labels, strict=True)]
    loss = float(np.mean([float(frame_loss) for frame_loss, _ in results]))
    predicted = np.stack([np.asarray(frame_pred) for _, frame_pred in results])
    return loss, mean_iou(predicted, labels, model.shape.classes)


def save(path: Path, model: SegNet, card: dict[str, Any]) -> None:
    """Write the weights and their JSON card (the net's shape, `card`, the weights' SHA-256), each atomically:
    temporary files renamed, weights first."""
    clash = [key for key in _RESERVED if key in card]
    if clash:
        raise ValueError(f"card keys {clash} are written by save itself")
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    with tmp.open("wb") as f:  # a file, not a name: equinox would add ".eqx" to a name without a suffix
        eqx.tree_serialise_leaves(f, model)
    full_card = {"kind": CARD_KIND, "net": asdict(model.shape), **card, "sha256": file_hash(tmp)}
    tmp_card = card_path(path).with_name(card_path(path).name + ".tmp")
    tmp_card.write_text(json.dumps(full_card, indent=2, sort_keys=True) + "\n")
    os.replace(tmp, path)
    os.replace(tmp_card, card_path(path))


def _net_shape(path: Path, card: dict[str, Any]) -> NetShape:
    net = card.get("net")
    try:
        return NetShape(channels=tuple(int(c) for c in net["channels"]), classes=int(net["classes"]))
    except (TypeError, KeyError, ValueError) as exc:
        raise ModelFileError(path, f"{card_path(path)}: bad net shape {net!r} ({exc})") from None


def load(path: Path) -> tuple[SegNet, dict[str, Any]]:
    """The saved net and its card, after the card's checks; the net is loaded once per process per file content."""
    card = read_card(path)
    return _load_model(str(path), card["sha256"], _net_shape(path, card)), card


@functools.lru_cache(maxsize=8)
def _load_model(path: str, sha256: str, shape: NetShape) -> SegNet:
    skeleton = SegNet(shape, key=jax.random.PRNGKey(0))  # its weights only give the leaves' shapes
    try:
        with open(path, "rb") as f:
            return eqx.tree_deserialise_leaves(f, skeleton)
    except (OSError, ValueError, RuntimeError, EOFError) as exc:
        raise ModelFileError(Path(path), f"segmentation model {path} does not fit its card's net ({exc})") from None


def time_per_step(shape: NetShape, settings: TrainSettings, n: int = 20, seed: int = 0) -> float:
    """Seconds per training step on random 150x200 batches, compilation excluded, the train loop's work included."""
    rng = np.random.default_rng(seed)
    pool = 4 * settings.batch_size
    images = rng.integers(0, 256, (pool, *IMAGE_SHAPE, 3), dtype=np.uint8)
    labels = rng.integers(0, shape.classes, (pool, *IMAGE_SHAPE), dtype=np.uint8)
    trainer = _Trainer(SegNet(shape, key=jax.random.PRNGKey(seed)), settings)
    batches = [rng.permutation(pool)[: settings.batch_size] for _ in range(n + 1)]
    trainer.step(images[batches[0]], labels[batches[0]]).block_until_ready()
    start = time.perf_counter()
    losses = [trainer.step(images[batch], labels[batch]) for batch in batches[1:]]
    _ = [float(loss) for loss in losses]
    return (time.perf_counter() - start) / n


def time_per_frame(model: SegNet, n: int = 20) -> float:
    """Seconds per `predict` of one random 150x200 frame, compilation excluded."""
    frame = np.random.default_rng(0).integers(0, 256, (*IMAGE_SHAPE, 3), dtype=np.uint8)
    predict(model, frame)
    start = time.perf_counter()
    for _ in range(n):
        predict(model, frame)
    return (time.perf_counter() - start) / n
