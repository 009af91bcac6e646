"""Scene -> model: the element, mesh, rigid bodies, fixed coordinates, joints, loads and initial velocity of a
scene, built once. A surface scene (plates, shells) gets a surface mesh (ancfgen.model.surface) with its edges'
supports, pressures and edge loads; its sensors may read a vector at a surface point. A solid scene gets a volume
mesh (ancfgen.model.volume) with its faces' supports and loads, its sensors points of the volume. Rigid bodies ([[body]], ancfgen.model.rigid.RigidBody2D) follow the mesh's coordinates in the
global vector, (x, y, theta) each (Model.body_dofs); their joints are rigid_point_ground2d / rigid_point_node2d /
rigid_slope2d / coordinate constraints.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import NotRequired, TypedDict

import numpy as np
import scipy.sparse as sps

from ancfgen.kernels.specialize import Specialization
from ancfgen.kernels.variants import variant_info
from ancfgen.model.assembly import Assembly
from ancfgen.model.constraints import ConstraintError, Constraints
from ancfgen.model.element import ElementType
from ancfgen.model.initial import rigid_velocity
from ancfgen.model.loads import LoadSet, element_line_load
from ancfgen.model.mesh import (
    BeamLine,
    Mesh,
    Section,
    arc_stations,
    element_parameters,
    helix_stations,
    line_mesh,
    section_rule,
    straight_stations,
    support_dofs,
)
from ancfgen.model.readouts import READOUT_QUANTITIES, NodeSectionForces, PointStress, Readout, SectionForces
from ancfgen.model.rigid import RigidBody2D
from ancfgen.model.rotation import node_rotation
from ancfgen.model.surface import (
    SurfaceMesh,
    edge_dofs,
    edge_load,
    point_weights,
    pressure_load,
    surface_mesh,
)
from ancfgen.model.volume import VolumeMesh, face_dofs, face_load, volume_mesh
from ancfgen.model.volume import point_weights as volume_point_weights
from ancfgen.scene.keys import SceneError
from ancfgen.scene.schema import (
    Arc,
    EdgeLoad,
    FaceLoad,
    Force,
    Gravity,
    Helix,
    Line,
    LineLoad,
    Load,
    Moment,
    PlateSection,
    Pressure,
    Scene,
    Sensor,
)
from ancfgen.solvers.dynamics import DynamicSettings
from ancfgen.solvers.eigen import natural_modes
from ancfgen.solvers.static import StaticResult, StaticSettings, solve_static


class SensorReading(TypedDict):
    """results.json ``sensors.<name>``: a nodal vector (``node``, ``vector``), a vector at a surface point (``at``,
    ``vector``) or a body's (x, y, theta) (``body``, ``coordinates``), its value and displacement (and, in a
    dynamic run, its velocity); a readout's (``quantity``: at a ``node`` or a station ``at``) its ``components``
    and value (and a rotation's rate as its velocity)."""

    node: NotRequired[int]
    at: NotRequired[list[float]]
    vector: NotRequired[str]
    body: NotRequired[str]
    coordinates: NotRequired[list[str]]
    quantity: NotRequired[str]  # a readout ("rotation", "section", ...): ``components``, no displacement
    components: NotRequired[list[str]]
    value: list[float]
    displacement: NotRequired[list[float]]
    velocity: NotRequired[list[float]]  # a rotation's: the angular velocity


@dataclass(frozen=True)
class SensorMap:
    """A sensor's reading as a linear map of the global coordinates: ``weights @ q[dofs]``, dofs (n, D) the
    coordinates of the n vectors it combines (one nodal vector, with weight 1; the nodal vectors of an element,
    with the shape functions' weights at a point), or a body's (x, y, theta)."""

    dofs: np.ndarray
    weights: np.ndarray

    def __call__(self, q: np.ndarray) -> np.ndarray:
        """The reading at the global vector ``q`` (coordinates or velocities)."""
        return self.weights @ np.asarray(q)[self.dofs]


@dataclass
class Model:
    """A scene built once: element type, mesh, assembly (mesh and bodies), loads, joints with their rows, and
    the initial velocity of a dynamic scene."""

    scene: Scene
    element: ElementType
    mesh: Mesh
    assembly: Assembly
    loads: LoadSet
    constraints: Constraints | None = None  # the joints (None: no [[joint]])
    joint_rows: list[list[int]] = field(default_factory=list)  # constraint rows of each joint
    v0: np.ndarray | None = None  # initial velocity (all DOFs)
    q0: np.ndarray | None = None  # initial coordinates (all DOFs; None: the reference, e_ref)
    sensor_maps: dict[str, SensorMap | Readout] = field(default_factory=dict)  # by name, in the scene's order

    @property
    def e_ref(self) -> np.ndarray:
        """The initial coordinates: the mesh's reference, then each rigid body's (x, y, theta)."""
        return self.assembly.e_ref

    def body_dofs(self, name: str) -> list[int]:
        """Global DOFs (x, y, theta) of the [[body]] called name."""
        return self.assembly.body_dofs(self.scene.body_index(name))

    def mesh_part(self, e: np.ndarray) -> np.ndarray:
        """The ANCF coordinates of a global vector (without the bodies')."""
        return np.asarray(e)[: self.mesh.n_dof]

    @classmethod
    def from_scene(cls, scene: Scene) -> Model:
        """In one pass: the element and its mesh (_element_and_mesh), the held coordinates ([[fix]] and the
        edges' [[support]]), the assembly, the loads, the sensors' maps, the joints and the initial velocity."""
        element, mesh = _element_and_mesh(scene)
        bodies = tuple(b.rigid_body() for b in scene.bodies)
        fixed = np.zeros(mesh.n_dof + sum(b.n_coordinates for b in bodies), bool)
        for i, fx in enumerate(scene.fixes):
            node = scene.node_index(fx.node)
            if fx.kind is not None:  # a line mesh's (Scene.validate)
                try:
                    fixed[support_dofs(mesh, node, fx.kind)] = True
                except ValueError as err:  # a roller on a line off the global axes
                    raise SceneError(f"{scene.source}: [fix[{i}].kind] {fx.kind} at node {fx.node}: {err}") from None
            for c in fx.coordinates:
                name, _, comp = c.partition(".")
                comps = range(element.n_components) if not comp else [element.components.index(comp)]
                for i in comps:
                    fixed[mesh.dof(node, name, i)] = True
        for i, sp in enumerate(scene.supports):  # a surface's edges or a solid's faces (Scene.validate)
            try:
                if isinstance(mesh, VolumeMesh):
                    assert sp.face is not None
                    fixed[face_dofs(mesh, sp.face, sp.kind)] = True
                else:
                    assert isinstance(mesh, SurfaceMesh) and sp.edge is not None
                    fixed[edge_dofs(mesh, sp.edge, sp.kind)] = True
            except ValueError as err:  # a component-wise support on an edge or face that is not along the axes
                raise SceneError(f"{scene.source}: [support[{i}]] {err}") from None
        asm = Assembly(mesh, fixed, bodies)
        released = set(scene.initial.released or ()) if scene.initial is not None else set()
        loads = _load_set(scene, mesh, asm, bodies, [(i, ld) for i, ld in enumerate(scene.loads)
                                                      if ld.name not in released])
        model = cls(scene, element, mesh, asm, loads)
        model.sensor_maps = {sn.name: model._sensor_map(i, sn) for i, sn in enumerate(scene.sensors)}
        model._add_joints()
        if scene.kind == "dynamic":
            model._initial_state()
            model._initial_velocity()
        return model

    @property
    def length_scale(self) -> float:
        """The size of the positions that the solvers' tolerances scale with: the beam line's length, or the
        longer side of a surface (max(a, b), its extents along x and y), the longest side of a solid."""
        if isinstance(self.mesh, VolumeMesh):
            return max(self.mesh.geometry.sides)
        if isinstance(self.mesh, SurfaceMesh):
            return max(self.mesh.geometry.a, self.mesh.geometry.b)
        assert isinstance(self.scene.geometry, Line | Arc | Helix)  # a line mesh's scene
        return self.scene.geometry.length

    def _sensor_map(self, i: int, sn: Sensor) -> SensorMap | Readout:
        """The linear map of [[sensor]] i: a body's (x, y, theta), a nodal vector, or the vector interpolated at
        a surface point (the derivative of r of the vector's order there: ancfgen.model.surface.point_weights);
        or a readout, not linear: a node's rotation (ancfgen.model.rotation), a beam's section forces, strain or
        stress (ancfgen.model.readouts; a SceneError naming the sensor when the variant or law gives none)."""
        if sn.quantity in READOUT_QUANTITIES:
            return self._readout(i, sn)
        if sn.quantity == "rotation":
            assert sn.node is not None  # (Scene.validate)
            return node_rotation(self.mesh, self.scene.node_index(sn.node))
        if sn.body is not None:
            return SensorMap(np.array([self.body_dofs(sn.body)]), np.ones(1))
        el, mesh = self.element, self.mesh
        if sn.at is not None:
            order = el.info.vector_orders()[el.vector_index(sn.vector)]
            if isinstance(mesh, VolumeMesh):
                u, v, w_ = sn.at
                k, w = volume_point_weights(mesh, u, v, w_, order)
            else:
                u, v = sn.at
                k, w = point_weights(_surface(mesh), u, v, order)
            return SensorMap(mesh.dofs[k].reshape(el.n_vectors, el.n_components), w)
        assert sn.node is not None  # a nodal sensor (Scene.validate)
        node = self.scene.node_index(sn.node)
        return SensorMap(np.array([[mesh.dof(node, sn.vector, i) for i in range(el.n_components)]]), np.ones(1))

    def _readout(self, i: int, sn: Sensor) -> Readout:
        where = f"{self.scene.source}: [sensor[{i}].quantity] {sn.quantity!r}"
        if sn.node is not None:  # section forces at a node, from the internal forces (Scene.validate)
            try:
                return NodeSectionForces(self.assembly, self.loads, self.scene.node_index(sn.node))
            except ValueError as why:
                raise SceneError(f"{self.scene.source}: [sensor[{i}].node] {why}") from None
        assert sn.at is not None  # a station (Scene.validate)
        if self.assembly.history is not None:
            raise SceneError(f"{where}: the law {self.element.law!r} is path-dependent; its stresses are the "
                             f"state at its integration points, which the recovery does not read (give node = "
                             f"... for the section forces at a node)")
        readout: Readout
        if sn.quantity == "section":
            readout = SectionForces(self.mesh, sn.at[0])
        else:
            E = self.scene.material.E if self.scene.material is not None else None
            readout = PointStress(self.mesh, sn.at[0], tuple(sn.at[1:]), sn.quantity, E)
        try:
            readout(self.mesh.e_ref)
        except NotImplementedError as why:  # a variant whose energy is not a function of the point's gradients
            raise SceneError(f"{where}: {self.element.variant} gives none at a station: {why}"
                             + ("; give node = ... for the section forces at a node" if sn.quantity == "section"
                                else "")) from None
        return readout

    def _add_joints(self) -> None:
        """Build each [[joint]] (ancfgen.scene.joints); an impossible one (unknown vector, redundant with the
        joints before it or with [[fix]], violated in the reference configuration) is a SceneError naming it."""
        scene = self.scene
        if not scene.joints:
            return
        cs = Constraints(self.assembly.n_dof)
        e_ref = self.e_ref
        for i, jt in enumerate(scene.joints):
            key = f"joint[{i}]"
            first = cs.m
            try:
                jt.build(self, cs)
                cs.check(e_ref, self.assembly.free)
            except ConstraintError as err:
                raise SceneError(f"{scene.source}: [{key}] {err}") from None
            rows = list(range(first, cs.m))
            g = cs.evaluate(e_ref, 0.0, jacobian=False)[0][rows]
            if np.max(np.abs(g)) > 1e-10 * self.length_scale:
                raise SceneError(f"{scene.source}: [{key}] the reference configuration violates this joint "
                                 f"at t = 0 (|g| = {np.max(np.abs(g)):.3g}); the scene starts from the "
                                 f"reference")
            self.joint_rows.append(rows)
        self.constraints = cs

    def _initial_state(self) -> None:
        """q0 from [initial] static: the static solution under the named loads at full value (profiles aside),
        with the [[fix]] coordinates held (a SceneError naming the key when it does not converge)."""
        ini = self.scene.initial
        if ini is None or not ini.static:
            return
        static = _load_set(self.scene, self.mesh, self.assembly, (),
                           [(i, dataclasses.replace(ld, profile=None)) for i, ld in enumerate(self.scene.loads)
                            if ld.name in ini.static])
        result = solve_static(self.assembly, static, StaticSettings(), length_scale=self.length_scale)
        if not result.converged:
            raise SceneError(f"{self.scene.source}: [initial.static] the static start under {list(ini.static)} "
                             f"did not converge: {result.message}")
        self.q0 = result.e

    def linearized_joints(self, e: np.ndarray) -> sps.csr_matrix | None:
        """The joints' Jacobian G on the free coordinates at ``e`` and t = 0 (natural_modes' G), None without
        joints."""
        if self.constraints is None:
            return None
        return self.constraints.evaluate(e, 0.0)[1][:, self.assembly.free]

    def _modal_velocity(self, mode: int, speed: float) -> np.ndarray:
        """The velocity field (all DOFs) of natural mode ``mode`` (1: the lowest) about the start state, held by
        [[fix]] and the joints linearized there (as the eigen analysis finds it), scaled so that the largest
        speed of a node's position is ``speed`` (the mode's largest entry positive: natural_modes)."""
        e = self.e_ref if self.q0 is None else self.q0
        try:
            modes = natural_modes(self.assembly, mode, e=e, G=self.linearized_joints(e))
        except (RuntimeError, ValueError) as err:
            raise SceneError(f"{self.scene.source}: [initial.mode] the natural modes of the start state: {err}"
                             ) from None
        if len(modes.omegas) < mode:
            raise SceneError(f"{self.scene.source}: [initial.mode] {mode} is more than the start state's "
                             f"{len(modes.omegas)} modes")
        shape = modes.shapes[mode - 1]
        positions = self.mesh.node_values(shape[: self.mesh.n_dof])[:, self.element.vector_index("r"),
                                                                    : self.element.dim]
        largest = float(np.max(np.linalg.norm(positions, axis=1))) if positions.size else 0.0
        if not largest > 0:
            raise SceneError(f"{self.scene.source}: [initial.mode] mode {mode} does not move the nodes' positions "
                             f"(f = {modes.frequencies[mode - 1]:.6g} Hz): no speed to scale it by")
        return shape * (speed / largest)

    def _initial_velocity(self) -> None:
        """v0 from [initial] (rigid motion plus a natural mode's velocity field; default at rest); it must leave
        [[fix]] coordinates at rest and satisfy the joints at velocity level, G v0 + dg/dt = 0 at t = 0."""
        scene, mesh = self.scene, self.mesh
        ini = scene.initial
        v0 = np.zeros(self.assembly.n_dof)
        if ini is not None and ini.mode is not None:
            assert ini.mode_speed is not None  # (Scene.validate)
            v0 += self._modal_velocity(ini.mode, ini.mode_speed)
        if ini is not None:
            v0[: mesh.n_dof] += rigid_velocity(mesh, ini.angular_velocity, ini.center, ini.velocity)
            w = ini.angular_velocity or 0.0
            center, velocity = np.array(ini.center or (0.0, 0.0)), np.array(ini.velocity or (0.0, 0.0))
            for k, body in enumerate(self.assembly.bodies):  # v = v0 + w x (x - c), theta' = w
                assert isinstance(body, RigidBody2D) and isinstance(w, float)  # a planar scene's [[body]]
                rel = np.array(body.position) - center
                v0[self.assembly.body_dofs(k)] += [velocity[0] - w * rel[1], velocity[1] + w * rel[0], w]
        scale = max(float(np.max(np.abs(v0))), 1e-300)
        moving = np.abs(v0[self.assembly.fixed]) > 1e-12 * scale
        if np.any(moving):
            dof = int(np.flatnonzero(self.assembly.fixed)[np.argmax(moving)])
            nv, dim = mesh.nodes.shape[1:]
            raise SceneError(f"{scene.source}: [initial] the rigid motion moves coordinates held by [[fix]] "
                             f"(node {dof // (nv * dim)}, {self.element.node_vectors[dof // dim % nv]}."
                             f"{'xyz'[dof % dim]}); fix fewer coordinates or move the center")
        cs = self.constraints
        if cs is not None:
            assert isinstance(self.scene.solver, DynamicSettings)  # from_scene: a dynamic scene
            dt = 1e-5 * max(self.scene.solver.t_end, 1e-300)
            e_ref = self.e_ref
            _, G, _ = cs.evaluate(e_ref, 0.0)
            g_t = (cs.evaluate(e_ref, dt, jacobian=False)[0] - cs.evaluate(e_ref, -dt, jacobian=False)[0]) / (2 * dt)
            rate = G @ v0 + g_t
            size = max(float(np.max(np.abs(G @ v0))), float(np.max(np.abs(g_t))))
            if np.max(np.abs(rate)) > 1e-6 * size + 1e-12:
                row = int(np.argmax(np.abs(rate)))
                joint = next(i for i, rows in enumerate(self.joint_rows) if row in rows)
                raise SceneError(f"{scene.source}: [initial] the initial velocity does not fit "
                                 f"joint[{joint}] ({cs.labels()[row]}: G v0 + dg/dt = {rate[row]:.3g} at "
                                 f"t = 0); give the [initial] motion that the joint prescribes (e.g. "
                                 f"angular_velocity = the hub's rate, center = the hub)")
        self.v0 = v0

    def sensors(self, e: np.ndarray, t: float = 0.0, qdd: np.ndarray | None = None) -> dict[str, SensorReading]:
        """Each [[sensor]] at the global vector ``e`` (and, for the section forces at nodes, the time t of the
        loads' factors and the accelerations qdd; None: at rest): its value and displacement from the
        reference."""
        out: dict[str, SensorReading] = {}
        e_ref = self.e_ref
        for sn in self.scene.sensors:
            read = self.sensor_maps[sn.name]
            if not isinstance(read, SensorMap):  # a readout: at a node (rotation, section) or at a station
                readout: SensorReading = {"quantity": sn.quantity, "components": list(read.components),
                                          "value": read(e, t, qdd).tolist()}
                if sn.node is not None:
                    readout["node"] = self.scene.node_index(sn.node)
                else:
                    readout["at"] = list(sn.at or ())
                out[sn.name] = readout
                continue
            value, ref = read(e), read(e_ref)
            reading: SensorReading = {"value": value.tolist(), "displacement": (value - ref).tolist()}
            if sn.body is not None:
                reading |= {"body": sn.body, "coordinates": ["x", "y", "theta"]}
            elif sn.at is not None:
                reading |= {"at": list(sn.at), "vector": sn.vector}
            else:
                assert sn.node is not None  # a nodal sensor (Scene.validate)
                reading |= {"node": self.scene.node_index(sn.node), "vector": sn.vector}
            out[sn.name] = reading
        return out

    def body_lines(self, e: np.ndarray) -> list[tuple[str, np.ndarray]]:
        """Each body as drawn: the segment of its length along its x axis through the centre of mass (2 x 2),
        or its centre of mass alone (1 x 2) when it has no length."""
        out = []
        for b in self.scene.bodies:
            x, y, theta = e[self.body_dofs(b.name)]
            half = 0.5 * (b.length or 0.0) * np.array([math.cos(theta), math.sin(theta)])
            out.append((b.name, np.array([[x, y] - half, [x, y] + half]) if b.length else np.array([[x, y]])))
        return out

    def solve(self, progress: Callable[[float], None] | None = None) -> StaticResult:
        """The static solve of a static scene (``progress(load_factor)`` after each step)."""
        s = self.scene.solver
        if not isinstance(s, StaticSettings):
            raise TypeError(f"{self.scene.source}: Model.solve is the static solve; this scene's analysis is "
                            f"{self.scene.kind}")
        return solve_static(self.assembly, self.loads, s, length_scale=self.length_scale, progress=progress)




def _load_set(scene: Scene, mesh: Mesh, asm: Assembly, bodies: Sequence[RigidBody2D],
              loads: Sequence[tuple[int, Load]]) -> LoadSet:
    """The LoadSet of ``loads`` ((index in scene.loads, record)) on the assembly's DOFs (``bodies``: the
    scene's, the first of the assembly's)."""
    out = LoadSet(mesh, asm.n_dof)
    for index, ld in loads:
        if isinstance(ld, Force):
            if ld.node is not None:
                node = scene.node_index(ld.node)
            else:
                node = mesh.node_at(*ld.at or ()) if isinstance(mesh, VolumeMesh) else _surface(mesh).node_at(*ld.at or ())
            out.add_force(node, ld.value, ld.vector, ld.profile)
        elif isinstance(ld, Moment) and not isinstance(ld.value, tuple):
            out.add_moment(scene.node_index(ld.node), ld.value, ld.vector, ld.profile)
        elif isinstance(ld, Moment):  # spatial (Scene.validate)
            try:
                out.add_spatial_moment(scene.node_index(ld.node), ld.value, ld.profile)
            except ValueError as why:  # a torque about a cable's tangent
                raise SceneError(f"{scene.source}: [load[{index}].value] {why}") from None
        elif isinstance(ld, Gravity):  # on the mesh, and m g on each body's x and y
            out.add_gravity(ld.g, [(asm.body_dofs(k), body.mass) for k, body in enumerate(bodies)], ld.profile)
        elif isinstance(ld, Pressure):
            out.add_vector(pressure_load(_surface(mesh), ld.value, ld.direction), ld.profile)
        elif isinstance(ld, EdgeLoad):
            out.add_vector(edge_load(_surface(mesh), ld.edge, ld.value), ld.profile)
        elif isinstance(ld, LineLoad):
            out.add_element_vectors(element_line_load(mesh, ld.value, ld.elements), ld.profile)
        elif isinstance(ld, FaceLoad):
            assert isinstance(mesh, VolumeMesh)  # a solid's (Scene.validate)
            out.add_vector(face_load(mesh, ld.face, ld.traction, ld.pressure), ld.profile)
    return out


def _element_and_mesh(scene: Scene) -> tuple[ElementType, Mesh]:
    """The element and its mesh, the element built once: a surface mesh of the scene's surface, or a line mesh
    whose section rule and specialization are decided first, from the scene."""
    ch, info = scene.element, variant_info(scene.element.variant)
    if scene.solid:
        assert scene.material is not None and isinstance(scene.elements, tuple)  # a solid's (Scene.validate)
        element = ElementType(ch.variant, ch.options, ch.quadrature, strategy=ch.strategy, law=scene.material.law)
        n_x, n_y, n_z = scene.elements
        return element, volume_mesh(element, scene.geometry.volume(), n_x, n_y, n_z,  # type: ignore[union-attr]
                                    scene.material)
    if scene.surface:
        assert isinstance(scene.section, PlateSection) and isinstance(scene.elements, tuple)  # Scene.validate
        assert scene.material is not None  # a surface's (Scene.validate)
        element = ElementType(ch.variant, ch.options, ch.quadrature, strategy=ch.strategy, law=scene.material.law)
        geometry = scene.geometry.surface()  # type: ignore[union-attr]  # a surface (scene.surface)
        n_x, n_y = scene.elements
        return element, surface_mesh(element, geometry, n_x, n_y, scene.section.thickness, scene.material)
    assert isinstance(scene.section, Section)  # a beam's (Scene.validate)
    line = _line(scene, info.n_nodes, info.dim)
    rule = section_rule(info.params, info.dim, scene.section)
    specialization = None
    if ch.specialize:  # the rule and/or the parameters of the (uniform) mesh compiled in
        fold = next((f for f in ("all", "section") if f in ch.specialize), "none")
        first = element_parameters(info.name, info.params, line.lengths[:1], scene.material, scene.section, rule,
                                   info.dim)[0]
        specialization = Specialization.of(info.params, first, quadrature="quadrature" in ch.specialize, fold=fold)
    element = ElementType(ch.variant, ch.options, ch.quadrature, section=rule, specialize=specialization,
                          strategy=ch.strategy, law=scene.material.law if scene.material is not None else None)
    mesh = line_mesh(element, line, scene.material, scene.section)
    if specialization:
        try:  # the folded values must be every element's (e.g. lengths that differ by rounding under "all")
            specialization.check(element.variant, element.params, mesh.params)
        except ValueError as err:
            raise SceneError(f"{scene.source}: [element] specialize = {list(ch.specialize)}: {err}") from None
    return element, mesh


def _surface(mesh: Mesh) -> SurfaceMesh:
    """The mesh of a surface scene (its loads, sensors and supports are checked to be one: Scene.validate)."""
    assert isinstance(mesh, SurfaceMesh)
    return mesh


def _line(scene: Scene, n_nodes: int, dim: int) -> BeamLine:
    """Where the scene's nodes go (ancfgen.model.mesh stations), before any element is built."""
    g, n_el = scene.geometry, scene.elements
    assert isinstance(g, Line | Arc | Helix) and isinstance(n_el, int)  # a beam's (Scene.validate)
    rotation = None if isinstance(g, Line) or g.axes is None else np.array(g.axes).T  # columns: the local axes
    if isinstance(g, Arc):
        return arc_stations(n_nodes, dim, g.center, g.radius, math.radians(g.start_angle),
                            math.radians(g.end_angle), n_el, rotation)
    if isinstance(g, Helix):
        return helix_stations(n_nodes, g.center, g.radius, g.pitch, g.turns, n_el, rotation)
    return straight_stations(n_nodes, g.start, g.end, n_el, g.up)
