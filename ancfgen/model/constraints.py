"""Constraints on the global coordinates, evaluated by the generated constraint kernels.

Each constraint instance is a type of the library (ancfgen.symbolic.constraints: coordinate, pin_ground,
pin_nodes, unit_length, slope_angle2d) applied to global DOFs, with parameters that are constants or
functions of time (rheonomic constraints). ``evaluate`` returns g(e, t), the sparse Jacobian G = dg/de and,
given multipliers, the tangent term d(G^T lambda)/de. Mesh-aware builders (``pin``, ``clamp``,
``rheonomic_clamp``, ``transverse_fibres``, ``prescribe``) add the usual ANCF joints.

Redundant constraints (rows of G that are linear combinations of others at the initial state) are an error
that names the constraints involved.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
import scipy.sparse as sps

from ancfgen.generated import constraints_binding as kernels
from ancfgen.model.mesh import Mesh

Param = float | Callable[[float], float]


class ConstraintError(ValueError):
    """A constraint definition is impossible: unknown node or vector, redundant or inconsistent rows."""


@dataclass
class _Group:
    kind: str
    dofs: list[list[int]] = field(default_factory=list)
    params: list[list[Param]] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)
    rows: list[int] = field(default_factory=list)  # first global row of each instance


class Constraints:
    """The constraint instances of a model, grouped by type: g(e, t) has ``m`` rows over ``n_dof``
    coordinates; sliding joints (``sliders``) are re-seated after each step."""

    def __init__(self, n_dof: int):
        """No constraints yet, on ``n_dof`` global coordinates."""
        self.n_dof = n_dof
        self.groups: dict[str, _Group] = {}
        self.m = 0
        self._arrays: dict[str, tuple] | None = None
        self.sliders: list[tuple[str, int, Mesh, int, list[int]]] = []  # kind, instance, mesh, sigma, point

    def after_step(self, e: np.ndarray) -> bool:
        """Re-seat sliding joints on the element that now holds their parameter; True if any moved (the
        sparsity pattern changed). Raises ConstraintError when a slider leaves its cable."""
        moved = False
        for kind, i, mesh, sigma, point in self.sliders:
            s = e[sigma]
            if not 0.0 <= s <= mesh.n_elements:
                raise ConstraintError(f"{self.groups[kind].labels[i]}: the sliding point left the cable "
                                      f"(sigma = {s:.6g} outside [0, {mesh.n_elements}])")
            k = min(int(s), mesh.n_elements - 1)
            if k != self.groups[kind].params[i][1]:
                self.groups[kind].dofs[i] = [*mesh.dofs[k], sigma, *point]
                self.groups[kind].params[i] = [mesh.params[k, mesh.element.params.index("L")], k]
                self._arrays = None
                moved = True
        return moved

    def add(self, kind: str, dofs: Iterable[int], params: Sequence[Param] = (), label: str = "") -> range:
        """One instance of a constraint type on global DOFs; returns its rows."""
        if kind not in kernels.SIZES:
            raise ConstraintError(f"unknown constraint type {kind!r}; known: {sorted(kernels.SIZES)}")
        n_q, n_g, n_c = kernels.SIZES[kind]
        dofs = [int(d) for d in dofs]
        if len(dofs) != n_q or len(params) != n_c:
            raise ConstraintError(f"{label or kind}: {kind} takes {n_q} DOFs and {n_c} parameters, "
                                  f"got {len(dofs)} and {len(params)}")
        if any(not 0 <= d < self.n_dof for d in dofs):
            raise ConstraintError(f"{label or kind}: DOF out of range 0..{self.n_dof - 1}")
        grp = self.groups.setdefault(kind, _Group(kind))
        grp.dofs.append(dofs)
        grp.params.append(list(params))
        grp.labels.append(label or kind)
        grp.rows.append(self.m)
        self.m += n_g
        self._arrays = None
        return range(self.m - n_g, self.m)

    # the size of a constraint residual: a length, dimensionless, or that of the coordinate it fixes
    _RESIDUAL_SIZE: ClassVar[dict[str, str]] = {"coordinate": "dof", "pin_ground2d": "dof", "pin_ground3d": "dof", "pin_nodes2d": "dof",
                      "pin_nodes3d": "dof", "unit_length2d": "one", "unit_length3d": "one",
                      "slope_angle2d": "one", "rigid_slope2d": "one", "orthogonal3d": "one"}

    def row_scales(self, coordinate_scales: np.ndarray) -> np.ndarray:
        """The size of each residual row for convergence tests (``coordinate_scales`` over all DOFs):
        pins and coordinates take their coordinates' size, direction and unit-length constraints 1, point
        joints and sliding joints a length (the largest coordinate size they touch)."""
        out = np.ones(self.m)
        for kind, grp in self.groups.items():
            n_g = kernels.SIZES[kind][1]
            size = self._RESIDUAL_SIZE.get(kind, "length")
            for dofs, row in zip(grp.dofs, grp.rows):
                scales = coordinate_scales[dofs]
                out[row:row + n_g] = 1.0 if size == "one" else (scales.min() if size == "dof" else scales.max())
        return out

    def labels(self) -> list[str]:
        """The label of every row (``label[k]`` for the k-th row of a multi-row instance)."""
        out = [""] * self.m
        for grp in self.groups.values():
            n_g = kernels.SIZES[grp.kind][1]
            for label, row in zip(grp.labels, grp.rows):
                for k in range(n_g):
                    out[row + k] = f"{label}[{k}]" if n_g > 1 else label
        return out

    def arrays(self) -> dict[str, tuple]:
        """Per constraint type: (dofs, rows, G rows, G cols, H rows, H cols), built once per pattern."""
        if self._arrays is None:
            self._arrays = {}
            for kind, grp in self.groups.items():
                n_q, n_g, _ = kernels.SIZES[kind]
                dofs = np.ascontiguousarray(grp.dofs, dtype=np.int32)
                rows = np.array(grp.rows)[:, None] + np.arange(n_g)[None, :]
                G_rows = np.repeat(rows, n_q, axis=1)
                G_cols = np.tile(dofs, (1, n_g))
                H_rows = np.repeat(dofs, n_q, axis=1)
                H_cols = np.tile(dofs, (1, n_q))
                self._arrays[kind] = (dofs, rows, G_rows.ravel(), G_cols.ravel(), H_rows.ravel(), H_cols.ravel())
        return self._arrays

    def parameters(self, grp: _Group, t: float) -> np.ndarray:
        """The parameters of every instance of a group at time t, (n, max(n_c, 1))."""
        n_c = max(kernels.SIZES[grp.kind][2], 1)
        c = np.zeros((len(grp.params), n_c))
        for i, ps in enumerate(grp.params):
            for j, p in enumerate(ps):
                c[i, j] = p(t) if callable(p) else p
        return c

    def evaluate(self, e: np.ndarray, t: float, lam: np.ndarray | None = None, jacobian: bool = True):
        """g (m,), G (m x n_dof CSR) or None, and d(G^T lam)/de (n_dof x n_dof CSR) when lam is given."""
        g = np.zeros(self.m)
        Gd, Gr, Gc, Hd, Hr, Hc = [], [], [], [], [], []
        for kind, grp in self.groups.items():
            dofs, rows, G_rows, G_cols, H_rows, H_cols = self.arrays()[kind]
            n_q, n_g, _ = kernels.SIZES[kind]
            n = len(dofs)
            gk = np.zeros((n, n_g))
            Gk = np.zeros((n, n_g * n_q)) if jacobian else None
            lk = np.ascontiguousarray(lam[rows]) if lam is not None else None
            Hk = np.zeros((n, n_q * n_q)) if lam is not None else None
            kernels.evaluate(kind, dofs, e, self.parameters(grp, t), lk, gk, Gk, Hk)
            g[rows.ravel()] = gk.ravel()
            if Gk is not None:  # jacobian
                Gd.append(Gk.ravel())
                Gr.append(G_rows)
                Gc.append(G_cols)
            if Hk is not None:  # lam given
                Hd.append(Hk.ravel())
                Hr.append(H_rows)
                Hc.append(H_cols)
        G = H = None
        if jacobian:
            G = sps.csr_matrix((np.concatenate(Gd) if Gd else [], (np.concatenate(Gr) if Gr else [],
                                np.concatenate(Gc) if Gc else [])), shape=(self.m, self.n_dof))
        if lam is not None:
            H = sps.csr_matrix((np.concatenate(Hd) if Hd else [], (np.concatenate(Hr) if Hr else [],
                                np.concatenate(Hc) if Hc else [])), shape=(self.n_dof, self.n_dof))
        return g, G, H

    def reaction(self, e: np.ndarray, t: float, lam: np.ndarray) -> np.ndarray:
        """G(e, t)^T lam on all DOFs, scattered from the kernels' blocks without forming G (the energy account
        books the joints' work every step)."""
        out = np.zeros(self.n_dof)
        for kind, grp in self.groups.items():
            dofs, rows, *_ = self.arrays()[kind]
            n_q, n_g, _ = kernels.SIZES[kind]
            n = len(dofs)
            gk, Gk = np.zeros((n, n_g)), np.zeros((n, n_g * n_q))
            kernels.evaluate(kind, dofs, e, self.parameters(grp, t), None, gk, Gk, None)
            np.add.at(out, dofs, np.einsum("igq,ig->iq", Gk.reshape(n, n_g, n_q), lam[rows]))
        return out

    def second_time_derivative(self, e: np.ndarray, v: np.ndarray, t: float, dt: float = 1e-4) -> np.ndarray:
        """d2/dt2 g(e + t v, t) at t: v^T (d2 g_k/de2) v exactly (from the Hessian kernel), plus the explicit
        time terms of rheonomic parameters by central differences in time (step dt)."""
        out = np.zeros(self.m)
        for r in range(self.m):  # v^T H_r v with lam = unit vector r
            lam = np.zeros(self.m)
            lam[r] = 1.0
            _, _, H = self.evaluate(e, t, lam, jacobian=False)
            out[r] = v @ (H @ v)
        gp, Gp, _ = self.evaluate(e, t + dt)
        g0, _, _ = self.evaluate(e, t, jacobian=False)
        gm, Gm, _ = self.evaluate(e, t - dt)
        return out + (gp - 2 * g0 + gm) / dt**2 + (Gp - Gm) @ v / dt

    def check(self, e: np.ndarray, free: np.ndarray, t: float = 0.0) -> None:
        """Raise ConstraintError for redundant rows (rank of G on the free DOFs below m)."""
        if self.m == 0:
            return
        _, G, _ = self.evaluate(e, t)
        Gf = G[:, free].toarray()
        for r in range(self.m):
            if not np.any(Gf[r]):
                raise ConstraintError(f"constraint {self.labels()[r]} acts only on fixed coordinates "
                                      f"(redundant with the boundary conditions)")
        rank = np.linalg.matrix_rank(Gf)
        if rank < self.m:
            labels = self.labels()
            for r in range(1, self.m + 1):
                if np.linalg.matrix_rank(Gf[:r]) < r:
                    raise ConstraintError(f"redundant constraints: {labels[r - 1]} depends on the ones before it "
                                          f"(rank {rank} < {self.m} rows)")


# ---- builders on ANCF meshes ---------------------------------------------------------------------------------
def _vector_dofs(mesh: Mesh, node: int, vector: str, where: str, spatial: bool = True) -> list[int]:
    """The global DOFs of a nodal vector: its spatial components, or with spatial=False all of them (with a
    geometrically exact beam's rotation angle)."""
    if not -mesh.n_nodes <= node < mesh.n_nodes:
        raise ConstraintError(f"{where}: node {node} out of range (mesh has {mesh.n_nodes} nodes)")
    n = mesh.element.dim if spatial else mesh.element.n_components
    try:
        return [mesh.dof(node % mesh.n_nodes, vector, i) for i in range(n)]
    except KeyError as err:
        raise ConstraintError(f"{where}: {err.args[0]}") from None


def pin(cs: Constraints, mesh: Mesh, node: int, other: int | None = None, at=None) -> range:
    """Node position to ground (at its reference position, or ``at``), or to another node."""
    d = mesh.element.dim
    a = _vector_dofs(mesh, node, "r", f"pin at node {node}")
    if other is not None:
        return cs.add(f"pin_nodes{d}d", a + _vector_dofs(mesh, other, "r", f"pin node {node}-{other}"),
                      label=f"pin node {node}-{other}")
    where = mesh.nodes[node % mesh.n_nodes, 0, :d] if at is None else at
    return cs.add(f"pin_ground{d}d", a, list(where), label=f"pin node {node}")


def clamp(cs: Constraints, mesh: Mesh, node: int) -> list[range]:
    """Position and every gradient held at their reference values (and a rotation angle component)."""
    d = mesh.element.dim
    rows = []
    for v, name in enumerate(mesh.element.node_vectors):
        rows.append(cs.add(f"pin_ground{d}d", _vector_dofs(mesh, node, name, f"clamp at node {node}"),
                           list(mesh.nodes[node % mesh.n_nodes, v, :d]), label=f"clamp node {node} {name}"))
        extra = _vector_dofs(mesh, node, name, f"clamp at node {node}", spatial=False)[d:]
        for i, dof in enumerate(extra, start=d):
            rows.append(cs.add("coordinate", [dof], [float(mesh.nodes[node % mesh.n_nodes, v, i])],
                               label=f"clamp node {node} {name}.{mesh.element.components[i]}"))
    return rows


def _turned(value0: float, angle: Callable[[float], float]) -> Callable[[float], float]:
    """t -> value0 + angle(t)."""
    return lambda t: value0 + angle(t)


def rheonomic_clamp(cs: Constraints, mesh: Mesh, node: int, angle: Callable[[float], float]) -> list[range]:
    """Planar clamp to a hub turning by angle(t) about the node's reference position: the position is held,
    and each gradient keeps its reference direction turned by angle(t) (its length stays free)."""
    if mesh.element.dim != 2:
        raise ConstraintError("rheonomic_clamp is planar")
    rows = [pin(cs, mesh, node)]
    rot = mesh.element.rotation_component
    if rot is not None:  # the node's angle is a coordinate: theta = theta_ref + angle(t)
        theta0 = float(mesh.nodes[node % mesh.n_nodes, 0, rot])
        dof = _vector_dofs(mesh, node, mesh.element.node_vectors[0], "rheonomic clamp", spatial=False)[rot]
        rows.append(cs.add("coordinate", [dof], [_turned(theta0, angle)],
                           label=f"rheonomic clamp node {node} theta"))
    for v, name in enumerate(mesh.element.node_vectors[1:], start=1):
        ref = mesh.nodes[node % mesh.n_nodes, v]
        phi0 = float(np.arctan2(ref[1], ref[0]))
        rows.append(cs.add("slope_angle2d", _vector_dofs(mesh, node, name, f"rheonomic clamp node {node}"),
                           [_turned(phi0, angle)], label=f"rheonomic clamp node {node} {name}"))
    return rows


def transverse_fibres(cs: Constraints, mesh: Mesh, nodes=None) -> list[range]:
    """|r_y| - 1 = 0 at the given nodes (default all): Matikainen et al. 2009, eq. 3.13."""
    d = mesh.element.dim
    nodes = range(mesh.n_nodes) if nodes is None else nodes
    return [cs.add(f"unit_length{d}d", _vector_dofs(mesh, k, "r_y", f"transverse fibre at node {k}"),
                   label=f"fibre node {k}") for k in nodes]


def slide(cs: Constraints, mesh: Mesh, sigma_dof: int, point_dofs: list[int], sigma0: float) -> range:
    """A point (two global DOFs, e.g. a rigid body's x and y) sliding without friction along the cable
    ``mesh``; ``sigma_dof`` is its massless sliding coordinate (rigid.SlidingCoordinate), sigma = element
    index + local xi, starting at sigma0. The joint moves from element to element as sigma does."""
    kind = f"slide_{mesh.element.variant}"
    if kind not in kernels.SIZES:
        raise ConstraintError(f"slide: no sliding joint for {mesh.element.variant}")
    if not 0 <= sigma0 <= mesh.n_elements:
        raise ConstraintError(f"slide: sigma0 = {sigma0} outside [0, {mesh.n_elements}]")
    k = min(int(sigma0), mesh.n_elements - 1)
    rows = cs.add(kind, [*mesh.dofs[k], sigma_dof, *point_dofs],
                  [mesh.params[k, mesh.element.params.index("L")], k], label=f"slide on element {k}")
    cs.sliders.append((kind, len(cs.groups[kind].dofs) - 1, mesh, sigma_dof, list(point_dofs)))
    return rows


def prescribe(cs: Constraints, mesh: Mesh, node: int, vector: str, component: int, value: Param) -> range:
    """One coordinate fixed or following value(t)."""
    dof = _vector_dofs(mesh, node, vector, f"prescribe node {node}", spatial=False)[component]
    return cs.add("coordinate", [dof], [value], label=f"prescribe node {node} {vector}[{component}]")
