"""Vector products of 3-vectors, for the hot paths of the equations of motion.

`numpy.cross` handles any axis and 2-vectors, and checks and moves axes on every call:
about 16 µs a call on (100, 3) arrays, where the equations of motion call it about 10 000
times a trim. `cross` does only what they need — the last axis, 3-vectors, broadcasting —
in the same floating-point operations, so its results are numpy's bit for bit (real and
complex: the complex-step derivatives pass through it); 7 µs a call. Measured on the
twin-jet: trim 0.27 → 0.21 s, linearize 0.25 → 0.21 s.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray


def cross(a: ArrayLike, b: ArrayLike) -> NDArray[Any]:
    """The vector product a × b along the last axis, broadcast over the others.

    Parameters
    ----------
    a, b : array_like, shapes (..., 3)
        3-vectors (any units; real or complex), broadcastable against each other.

    Returns
    -------
    ndarray, shape (..., 3)
        a × b = (a₁b₂ − a₂b₁, a₂b₀ − a₀b₂, a₀b₁ − a₁b₀), as `numpy.cross` computes it.

    Raises
    ------
    ValueError
        If the last axis of either is not of length 3.
    """
    a, b = np.asarray(a), np.asarray(b)
    if a.shape[-1:] != (3,) or b.shape[-1:] != (3,):
        raise ValueError(f"cross needs 3-vectors, not shapes {a.shape} and {b.shape}")
    out = np.empty(np.broadcast_shapes(a.shape, b.shape), dtype=np.result_type(a, b))
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    # numpy.cross's own order of operations: a product, then the other one subtracted.
    np.multiply(a1, b2, out=out[..., 0])
    out[..., 0] -= a2 * b1
    np.multiply(a2, b0, out=out[..., 1])
    out[..., 1] -= a0 * b2
    np.multiply(a0, b1, out=out[..., 2])
    out[..., 2] -= a1 * b0
    return out
