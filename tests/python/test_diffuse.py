"""xbsc.diffuse on problems with a known answer."""

import numpy as np
import pytest

import xbsc


def test_two_fixed_columns_give_a_linear_ramp():
    # Zero flux through the top and bottom, fixed left and right columns: u = x / (W - 1).
    height, width = 12, 41
    rgba = np.zeros((height, width, 4), dtype=np.uint8)
    rgba[:, 0] = (255, 0, 0, 255)
    rgba[:, -1] = (0, 0, 255, 255)
    rgba[5, 7] = (9, 9, 9, 254)  # alpha below 255: free, its colour ignored
    solution, stats = xbsc.diffuse(rgba, tolerance=1e-6)
    ramp = np.arange(width) / (width - 1)
    np.testing.assert_allclose(solution[..., 2], np.broadcast_to(ramp, (height, width)), atol=1e-5)
    np.testing.assert_allclose(solution[..., 0], 1 - solution[..., 2], atol=1e-5)
    np.testing.assert_array_equal(solution[..., 1], 0)
    assert stats["fixed_pixels"] == 2 * height and stats["free_pixels"] == height * (width - 2)
    # The solver stops at the tolerance, or at the f32 rounding floor where that is larger
    # (see SolveStats::converged): on this small ramp the floor is about 2e-6, so the residual
    # may end above the 1e-6 asked for, and the ramp itself is what is held to 1e-5 above.
    assert stats["converged"] and stats["residual"] <= 1e-5
    assert (stats["width"], stats["height"]) == (width, height)


def test_values_with_a_mask_solve_the_same_problem_as_the_image():
    rng = np.random.default_rng(3)
    rgba = np.zeros((30, 20, 4), dtype=np.uint8)
    fixed = rng.random((30, 20)) < 0.05
    rgba[fixed] = np.concatenate([rng.integers(0, 256, (fixed.sum(), 3)), np.full((fixed.sum(), 1), 255)], axis=1)
    from_image, _ = xbsc.diffuse(rgba)
    values = rgba[..., :3] / np.float64(255)
    from_values, _ = xbsc.diffuse(values, fixed)
    np.testing.assert_array_equal(from_image, from_values)


def test_four_channels_and_a_constant_solution():
    # One fixed value everywhere it is fixed: the solution is that value everywhere.
    values = np.zeros((16, 16, 4))
    mask = np.zeros((16, 16), dtype=bool)
    mask[3, 4] = mask[12, 9] = True
    values[mask] = [0.25, 0.5, 0.75, 0.125]
    solution, stats = xbsc.diffuse(values, mask)
    assert solution.shape == (16, 16, 4) and solution.dtype == np.float32
    np.testing.assert_allclose(solution, np.broadcast_to([0.25, 0.5, 0.75, 0.125], (16, 16, 4)), atol=1e-5)
    assert stats["fixed_pixels"] == 2


def test_a_stride_or_fortran_order_input_is_read_as_its_values():
    rgba = np.zeros((10, 14, 4), dtype=np.uint8)
    rgba[:, 0] = (0, 0, 0, 255)
    rgba[:, -1] = (255, 255, 255, 255)
    reference, _ = xbsc.diffuse(rgba)
    fortran = np.asfortranarray(rgba)
    assert np.array_equal(xbsc.diffuse(fortran)[0], reference)
    wide = np.zeros((10, 28, 4), dtype=np.uint8)
    wide[:, ::2] = rgba
    assert np.array_equal(xbsc.diffuse(wide[:, ::2])[0], reference)
