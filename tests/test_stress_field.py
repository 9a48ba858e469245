"""Coarse-grained stress field: conservation of the global tensor and placement of disks."""
import numpy as np
import pytest

from postproc.stress_field import (cell_indices, coarse_grained_field, global_stress,
                                   smoothed_field, wrap_positions)

L = 10.0
N_CELLS = 5  # cells of side 2


def test_field_average_is_the_global_tensor():
    rng = np.random.default_rng(0)
    positions = rng.uniform(-L, 2 * L, size=(500, 2))  # many outside [0, L)
    disk_stress = rng.normal(size=(500, 3)) * [1.0, 2.0, 0.5]
    field, edges = coarse_grained_field(positions, disk_stress, L, N_CELLS)
    assert field.shape == (N_CELLS, N_CELLS, 3)
    np.testing.assert_array_equal(edges, [0.0, 2.0, 4.0, 6.0, 8.0, 10.0])
    # same sum regrouped: only summation-order rounding (~1e-16 per term) differs
    np.testing.assert_allclose(field.mean(axis=(0, 1)), global_stress(disk_stress, L),
                               rtol=0, atol=1e-12)


def test_hand_built_disks_give_the_hand_computed_field():
    positions = np.array([[1.0, 1.0], [1.5, 0.2], [9.0, 3.0], [5.0, 5.0]])
    disk_stress = np.array([[4.0, 0.0, 8.0], [4.0, 4.0, 0.0], [-2.0, 6.0, 1.0], [1.0, 1.0, 1.0]])
    field, _ = coarse_grained_field(positions, disk_stress, L, N_CELLS)
    expected = np.zeros((N_CELLS, N_CELLS, 3))
    expected[0, 0] = [8.0, 4.0, 8.0]   # the first two disks share cell (0, 0)
    expected[4, 1] = [-2.0, 6.0, 1.0]
    expected[2, 2] = [1.0, 1.0, 1.0]
    # cell area 4 and exact binary fractions: the result is exact
    np.testing.assert_array_equal(field, expected / 4.0)
    # sums (7, 11, 10) over L^2 = 100; the divisions round in the last bit
    assert global_stress(disk_stress, L) == pytest.approx([0.07, 0.11, 0.10], rel=1e-15)
    assert field.mean(axis=(0, 1)) == pytest.approx([0.07, 0.11, 0.10], abs=1e-12)


@pytest.mark.parametrize("position, cell", [
    ((3.0, 7.0), (1, 3)),
    ((13.0, 7.0), (1, 3)),      # one period to the right
    ((3.0, -3.0), (1, 3)),      # one period below
    ((-17.0, 27.0), (1, 3)),    # several periods away
    ((-0.5, 0.5), (4, 0)),      # just left of the origin wraps to the last column
    ((10.0, 0.0), (0, 0)),      # x = L is x = 0
    ((-1e-17, 2.0), (0, 1)),    # mod would give exactly L here; it belongs at 0
    ((9.999999999999998, 4.0), (4, 2)),
])
def test_single_disk_lands_in_its_cell_after_wrapping(position, cell):
    field, _ = coarse_grained_field(np.array([position]), np.array([[1.0, 2.0, 3.0]]), L, N_CELLS)
    hit = np.argwhere(np.any(field != 0, axis=2))
    assert hit.tolist() == [list(cell)]
    np.testing.assert_array_equal(field[cell], np.array([1.0, 2.0, 3.0]) / 4.0)


def test_wrapped_positions_lie_in_the_cell():
    wrapped = wrap_positions(np.array([[-1e-17, 10.0], [-10.0, 25.0], [3.0, -0.25]]), L)
    assert np.all((wrapped >= 0) & (wrapped < L))
    np.testing.assert_array_equal(wrapped, [[0.0, 0.0], [0.0, 5.0], [3.0, 9.75]])
    ix, iy = cell_indices(np.array([[9.999999999999998, 0.0]]), L, N_CELLS)
    assert (ix[0], iy[0]) == (4, 0)


@pytest.mark.parametrize("sigma", [0.5, 1.0, 3.0])
def test_smoothing_preserves_the_mean_and_spreads_across_the_boundary(sigma):
    rng = np.random.default_rng(1)
    positions = rng.uniform(0, L, size=(200, 2))
    disk_stress = rng.normal(size=(200, 3))
    raw, _ = coarse_grained_field(positions, disk_stress, L, N_CELLS)
    smooth, edges = smoothed_field(positions, disk_stress, L, N_CELLS, sigma)
    assert smooth.shape == raw.shape and edges.size == N_CELLS + 1
    # normalised kernel with periodic wrap: the sum is unchanged up to rounding
    np.testing.assert_allclose(smooth.mean(axis=(0, 1)), raw.mean(axis=(0, 1)), rtol=0, atol=1e-12)
    assert np.all(smooth.std(axis=(0, 1)) < raw.std(axis=(0, 1)))


def test_smoothing_wraps_around_the_periodic_boundary():
    field, _ = smoothed_field(np.array([[0.5, 5.0]]), np.array([[1.0, 0.0, 0.0]]), L, N_CELLS, 1.0)
    # a disk in the first column feeds the last column as much as the second one
    assert field[4, 2, 0] == pytest.approx(field[1, 2, 0], rel=1e-12)  # symmetry, up to rounding
    assert field[4, 2, 0] > 0 and np.all(field[..., 1:] == 0)


def test_mismatched_inputs_are_refused():
    with pytest.raises(ValueError):
        coarse_grained_field(np.zeros((3, 2)), np.zeros((2, 3)), L, N_CELLS)
