"""Box geometry used by every stage: boxes are ``(left, top, width, height)`` in the last axis
of numpy arrays, in pixels."""

from __future__ import annotations

import numpy as np


def interpolate_boxes(a: np.ndarray, b: np.ndarray, n: int) -> np.ndarray:
    """The ``n`` boxes strictly between box ``a`` and box ``b`` (``n + 1`` frames apart),
    linearly: what the tracker, the facts and the corrected tracks put in a gap."""
    w = (np.arange(1, n + 1) / (n + 1))[:, None]
    return (1 - w) * a + w * b


def centre_size(box: np.ndarray) -> np.ndarray:
    """Boxes (ltwh in the last axis) as (centre x, centre y, width, height)."""
    return np.concatenate([box[..., :2] + box[..., 2:] / 2, box[..., 2:]], axis=-1)


def from_centre_size(z: np.ndarray) -> np.ndarray:
    """(centre x, centre y, width, height) back to ltwh, no side under one pixel (a filter's
    state may shrink a box through zero)."""
    size = np.maximum(z[..., 2:], 1.0)
    return np.concatenate([z[..., :2] - size / 2, size], axis=-1)


def box_intersection(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Intersection areas of boxes ``a`` and ``b`` (ltwh in the last axis), broadcast."""
    iw = np.minimum(a[..., 0] + a[..., 2], b[..., 0] + b[..., 2]) - np.maximum(a[..., 0], b[..., 0])
    ih = np.minimum(a[..., 1] + a[..., 3], b[..., 1] + b[..., 3]) - np.maximum(a[..., 1], b[..., 1])
    return np.clip(iw, 0, None) * np.clip(ih, 0, None)


def box_iou(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """IoU of boxes ``a`` and ``b`` (ltwh in the last axis), broadcast."""
    inter = box_intersection(a, b)
    return inter / np.maximum(a[..., 2] * a[..., 3] + b[..., 2] * b[..., 3] - inter, 1e-9)


def iou_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """IoU of every box in ``a`` (n,4 ltwh) with every box in ``b`` (m,4)."""
    return box_iou(a[:, None], b[None])


def centre_cost(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Centre distance divided by the mean height of the two boxes."""
    ac = a[:, :2] + a[:, 2:] / 2
    bc = b[:, :2] + b[:, 2:] / 2
    d = np.linalg.norm(ac[:, None] - bc[None], axis=2)
    return d / ((a[:, 3][:, None] + b[:, 3][None]) / 2)
