"""Vectorised STL evaluation helpers: predicate margins and sliding-window min/max.

Time is the second-to-last axis of the margins array [..., T, P] (P predicates); each formula
node evaluates itself over a time range (``Formula.evaluate_range``). Temporal operators use
the van Herk / Gil-Werman sliding-window algorithm: O(T) per window size, no Python loop over
time steps or batch elements.
"""

from __future__ import annotations

import numpy as np


def predicate_margins(traj: np.ndarray, preds) -> np.ndarray:
    """coef . x + const for every predicate: [..., T, P]."""
    coef = np.array([p.coef for p in preds], dtype=float).T  # [n, P]
    const = np.array([p.const for p in preds], dtype=float)
    return traj @ coef + const


def sliding(x: np.ndarray, width: int, take_min: bool) -> np.ndarray:
    """out[..., t] = min (or max) of x[..., t : t + width] along the last axis; length T - width + 1."""
    if width == 1:
        return x
    n = x.shape[-1]
    if n == width:
        return x.min(axis=-1, keepdims=True) if take_min else x.max(axis=-1, keepdims=True)
    blocks = -(-n // width)
    if x.dtype == bool:
        fill = take_min  # min of bools is 'all': pad with True; max is 'any': pad with False
    else:
        fill = np.inf if take_min else -np.inf
    padded = np.full(x.shape[:-1] + (blocks * width,), fill, dtype=x.dtype)
    padded[..., :n] = x
    ufunc = np.minimum if take_min else np.maximum
    xb = padded.reshape(x.shape[:-1] + (blocks, width))
    prefix = ufunc.accumulate(xb, axis=-1).reshape(padded.shape)
    suffix = ufunc.accumulate(xb[..., ::-1], axis=-1)[..., ::-1].reshape(padded.shape)
    m = n - width + 1
    return ufunc(suffix[..., :m], prefix[..., width - 1 : width - 1 + m])
