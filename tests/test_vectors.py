"""`flexloads.vectors.cross` against numpy.cross: the same bits, real and complex."""

import numpy as np
import pytest

from flexloads.vectors import cross

SHAPES = [((3,), (3,)), ((100, 3), (100, 3)), ((3,), (100, 3)), ((100, 3), (3,)),
          ((4, 1, 3), (5, 3))]  # fmt: skip


@pytest.mark.parametrize(("shape_a", "shape_b"), SHAPES)
@pytest.mark.parametrize("kind", [float, complex])
def test_cross_is_numpys_bit_for_bit(shape_a, shape_b, kind) -> None:
    rng = np.random.default_rng(5)
    a = rng.standard_normal(shape_a).astype(kind)
    b = rng.standard_normal(shape_b).astype(kind)
    if kind is complex:  # a complex step's tiny imaginary parts, as the derivatives make
        a = a + 1e-20j * rng.standard_normal(shape_a)
    np.testing.assert_array_equal(cross(a, b), np.cross(a, b))


def test_cross_of_the_axes_is_the_right_handed_frame_and_other_shapes_are_refused() -> None:
    x, y, z = np.eye(3)
    np.testing.assert_array_equal(cross(x, y), z)
    np.testing.assert_array_equal(cross(y, z), x)
    np.testing.assert_array_equal(cross(z, x), y)
    with pytest.raises(ValueError, match="3-vectors"):
        cross(np.ones(2), np.ones(2))
