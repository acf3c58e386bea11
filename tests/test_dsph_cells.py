"""dsph.cells: the counting sort (permutation, cell order, stability), neighbour sets identical to a
brute-force search in 2-D and 3-D, and the grid size against the solver's MapCells in Run.out."""
import re

import numba
import numpy as np
import pytest
from conftest import FIXTURES

from dsph.casexml import read_casexml
from dsph.cells import CellGrid, build_cell_list, neighbour_lists


def _points(rng, n, dim, lo=0.0, hi=1.0):
    p = rng.uniform(lo, hi, size=(n, 3))
    if dim == 2:
        p[:, 1] = 0.25  # the 2-D plane
    return p


def _brute(points, pos, radius, dim):
    axes = [0, 2] if dim == 2 else [0, 1, 2]
    d2 = ((points[:, None, axes] - pos[None, :, axes]) ** 2).sum(axis=-1)
    return [set(np.nonzero(row <= radius ** 2)[0]) for row in d2]


@pytest.mark.parametrize("dim", [2, 3])
def test_counting_sort(dim):
    rng = np.random.default_rng(1)
    pos = _points(rng, 700, dim)
    cl = build_cell_list(pos, dim, h=0.05)
    assert sorted(cl.order) == list(range(len(pos)))                     # a permutation
    sorted_cells = cl.cell[cl.order]
    assert np.all(np.diff(sorted_cells) >= 0)                            # grouped by cell
    same = np.diff(sorted_cells) == 0
    assert np.all(np.diff(cl.order)[same] > 0)                           # stable within a cell
    np.testing.assert_array_equal(np.diff(cl.begin), np.bincount(cl.cell, minlength=cl.grid.ncell))
    # cell index = cx + nx (cy + ny cz), x fastest, cells of 2h
    c = np.floor((pos - cl.grid.origin) / 0.1).astype(int)
    if dim == 2:
        c[:, 1] = 0
        assert cl.grid.ncells[1] == 1
    n = cl.grid.ncells
    np.testing.assert_array_equal(cl.cell, c[:, 0] + n[0] * (c[:, 1] + n[1] * c[:, 2]))


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("size_over_radius", [1.0, 0.5, 1.7])
def test_neighbours_equal_brute_force(dim, size_over_radius):
    rng = np.random.default_rng(7 + dim)
    pos = _points(rng, 900 if dim == 3 else 500, dim)
    # clustered duplicates and points on cell faces stress the boundaries
    pos[:20] = pos[20:40]
    pos[40:50, 0] = 0.5
    radius = 0.08 if dim == 2 else 0.15
    cl = build_cell_list(pos, dim, size=size_over_radius * radius)
    queries = np.concatenate([pos[:100], _points(rng, 200, dim, -0.2, 1.2)])  # some outside the grid
    offsets, index = neighbour_lists(queries, pos, cl, radius)
    want = _brute(queries, pos, radius, dim)
    got = [set(index[offsets[i]:offsets[i + 1]]) for i in range(len(queries))]
    assert got == want
    assert len(index) == sum(len(s) for s in want)  # no duplicates
    assert sum(len(s) for s in want) > 5 * len(queries)  # the test really sees neighbours


def test_result_does_not_depend_on_threads(thread_counts):
    rng = np.random.default_rng(3)
    pos = _points(rng, 2000, 3)
    cl = build_cell_list(pos, 3, h=0.03)
    numba.set_num_threads(1)
    a = neighbour_lists(pos, pos, cl, 0.06)
    numba.set_num_threads(2)
    b = neighbour_lists(pos, pos, cl, 0.06)
    assert thread_counts == [1, 2]
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])


def test_given_grid_must_hold_the_points():
    grid = CellGrid.from_domain([0, 0, 0], [1, 1, 1], 0.1, 3)
    pos = np.array([[0.5, 0.5, 0.5], [1.0, 1.0, 1.0], [1.2, 0.5, 0.5]])
    with pytest.raises(ValueError, match="1 points lie outside"):
        build_cell_list(pos, 3, grid=grid)
    cl = build_cell_list(pos[:2], 3, grid=grid)  # a point on the upper face is in the last cell
    assert cl.cell[1] == grid.ncell - 1


@pytest.mark.parametrize("case", ["cylinder_entry_2d", "cylinder_fall_2d", "dambreak_2d"])
def test_map_cells_equal_solver_runout(case):
    """Grid of cells 2h over the map domain = MapCells printed by the solver."""
    c = read_casexml(FIXTURES / "gencase" / case / "Case.xml")
    lo, hi = c.domain.limits(*c.particle_box, c.constants.h)
    grid = CellGrid.from_domain(lo, hi, 2 * c.constants.h, c.dim)
    text = (FIXTURES / "solver" / case / "Run.out").read_text()
    want = tuple(int(v) for v in re.search(r"^MapCells=\((\d+),(\d+),(\d+)\)", text, re.M).groups())
    assert tuple(grid.ncells) == want
