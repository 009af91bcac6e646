"""Line meshes of 2- and 3-node elements: node numbering along the line, mid nodes at element midpoints on
the geometry (on the arc for arcs), connectivity [2k, 2k+1, 2k+2], the end node."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from ancfgen.model.element import ElementType
from ancfgen.model.mesh import Material, Section, circular_arc, straight_line

MAT, SEC = Material(1.0e9, 0.0, 1000.0), Section("rectangle", 0.1, 0.05)


def _three_node(dim):
    """A stand-in for a 3-node element (only what the builders read)."""
    vectors = ["r", "r_y"] if dim == 2 else ["r", "r_y", "r_z"]
    return SimpleNamespace(variant="three_node", n_nodes=3, dim=dim, node_vectors=vectors, params=["L", "E"],
                           components=("x", "y", "z")[:dim], section="rectangle", law=None,
                           info=SimpleNamespace(law_params={}))


@pytest.mark.parametrize("dim", [2, 3])
def test_three_node_straight_line(dim):
    start, end = np.array([0.1, 0.2, -0.3][:dim]), np.array([1.9, 0.8, 0.4][:dim])
    m = straight_line(_three_node(dim), start, end, 4, MAT, SEC)
    assert m.n_nodes == 9 and m.end_node == 8
    np.testing.assert_array_equal(m.connectivity, [[0, 1, 2], [2, 3, 4], [4, 5, 6], [6, 7, 8]])
    np.testing.assert_allclose(m.nodes[:, 0], start + np.linspace(0, 1, 9)[:, None] * (end - start), atol=1e-15)
    np.testing.assert_allclose(m.params[:, 0], np.linalg.norm(end - start) / 4)
    assert m.dofs.shape == (4, 3 * len(m.element.node_vectors) * dim)


@pytest.mark.parametrize("dim", [2, 3])
def test_three_node_arc_has_mid_nodes_on_the_arc(dim):
    c, R, a0, a1, n = np.array([0.2, -0.1]), 1.3, 0.3, 1.9, 3
    m = circular_arc(_three_node(dim), c, R, a0, a1, n, MAT, SEC)
    pos = m.nodes[:, 0, :2]
    np.testing.assert_allclose(np.linalg.norm(pos - c, axis=1), R, rtol=1e-14)
    phi = np.arctan2(pos[:, 1] - c[1], pos[:, 0] - c[0])
    np.testing.assert_allclose(phi, a0 + (a1 - a0) * np.arange(2 * n + 1) / (2 * n), atol=1e-14)
    # the mid node of element k lies half-way (in arc length) between its end nodes
    for k, (i, j, l) in enumerate(m.connectivity):
        assert phi[j] == pytest.approx((phi[i] + phi[l]) / 2, abs=1e-14)
    np.testing.assert_allclose(m.params[:, 0], R * (a1 - a0) / n)
    assert m.end_node == 2 * n


def test_two_node_numbering_unchanged():
    m = straight_line(ElementType("cable2d"), [0, 0], [1, 0], 5, MAT, SEC)
    np.testing.assert_array_equal(m.connectivity, np.stack([np.arange(5), np.arange(1, 6)], 1))
    assert m.end_node == 5 and m.n_nodes == 6
