"""Scenes: what to solve, from a TOML file or built in Python.

Schema (every key; see docs/scenes.md for a worked example):

    name = "cantilever"                      # used for the default output folder
    description = "..."                      # optional
    [geometry]  kind = "line", start = [x, y], end = [x, y]
                kind = "arc",  center = [x, y], radius = R, start_angle = a0, end_angle = a1  (degrees)
    [mesh]      elements = N
    [element]   variant = "cable2d" | "beam2d_full"
                options = { axial_strain = "biot", ... }       # the variant's options (optional)
                quadrature = { axial = 5, bending = 4 }          # points per term (per direction: [nx, ny])
                strategy = "preint"                             # kernels (ancfgen.strategies; default: measured)
                specialize = ["quadrature", "section"]          # kernels compiled for this scene (ancfgen.specialize)
    [material]  E = ..., nu = 0.0, rho = 0.0
    [section]   shape = "rectangle", height = h, width = w    |  shape = "circle", diameter = d
                (optional shear_factor = k_s; default Cowper's)
    [[fix]]     node = 0, coordinates = ["r", "r_x.y"]         # a whole vector, or one component (.x/.y)
    [[load]]    kind = "force",   node = -1, value = [Fx, Fy], vector = "r"
                kind = "moment",  node = -1, value = M, vector = "r_x"
                kind = "gravity", g = [gx, gy]
    [[body]]    name = "crank", shape = "rectangle", length = l, height = h, thickness = t, density = rho
                | mass = m, inertia = J;  position = [x, y], angle = a (degrees)   # planar rigid bodies
    [[sensor]]  name = "tip", node = -1, vector = "r"          # reports value and displacement
                name = "c", body = "crank"                     # a body's (x, y, theta)
    [[joint]]   kind = "pin", node = 0, to_node = 5 | at = [x, y]   # (dynamic and eigen analyses)
                kind = "clamp", node = 0
                kind = "rheonomic_clamp", node = 0, angle = { kind = "spin_up", omega_s = 6.0, T_s = 15.0 }
                kind = "transverse_fibres", nodes = "all" | [0, 3]
                kind = "prescribe", node = -1, vector = "r", component = "y", value = 0.0,
                                    motion = { kind = "harmonic", amplitude = 0.01, frequency = 2.0 }
                kind = "prescribe", body = "slider", coordinate = "x" | "y" | "theta", value, motion
                kind = "body_pin", body = "crank", point = [sx, sy], node = 0 | at = [x, y]
                kind = "body_clamp", body = "crank", point = [sx, sy], node = 0
                kind = "body_drive", body = "crank", angle = { kind = "spin_up", ... }
    [initial]   angular_velocity = w, center = [x, y], velocity = [vx, vy]   # rigid motion (dynamic)
    [solver]    kind = "static", initial_step, min_step, max_step, growth, max_iterations,
                rtol_residual, atol_residual, rtol_increment
                kind = "dynamic", t_end, h, rho_inf, scheme, newton, ... (ancfgen.dynamics.DynamicSettings),
                                  output_every = 1
                kind = "eigen", modes = 6, about = "reference" | "static" (+ the static keys)
    [output]    folder = "results/<name>", plot = true, vtu_every = <frames <= 200>

Node indices count from 0; negative ones count from the end (-1 = last node). Every value is checked,
and an error names the file and the key. Rigid bodies need a dynamic analysis. Profiles (joint angles and motions) are those of
ancfgen.profiles: spin_up (omega_s, T_s), constant_rate (omega), harmonic (amplitude, frequency).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import MISSING, dataclass, field, fields
from pathlib import Path

from ancfgen.kernels.variants import OptionError, available_variants, variant_info
from ancfgen.model.mesh import Material, Section
from ancfgen.model.profiles import KINDS as PROFILE_KINDS
from ancfgen.model.profiles import Profile
from ancfgen.model.rigid import RigidBody2D
from ancfgen.model.strategies import STRATEGIES
from ancfgen.solvers.dynamics import DynamicSettings
from ancfgen.solvers.static import StaticSettings


class SceneError(ValueError):
    """A scene value is missing, unknown or impossible; the message names the file and the key."""


@dataclass(frozen=True)
class Line:
    start: tuple[float, ...]  # 2 coordinates, or 3 for spatial elements
    end: tuple[float, ...]
    up: tuple[float, float, float] = (0.0, 0.0, 1.0)  # spatial elements: the direction of r_z

    @property
    def length(self) -> float:
        return math.dist(self.start, self.end)


@dataclass(frozen=True)
class Arc:
    center: tuple[float, float]
    radius: float
    start_angle: float  # degrees
    end_angle: float

    @property
    def length(self) -> float:
        return self.radius * math.radians(abs(self.end_angle - self.start_angle))


@dataclass(frozen=True)
class ElementChoice:
    variant: str
    options: dict[str, str] = field(default_factory=dict)
    quadrature: dict[str, int | list[int]] = field(default_factory=dict)
    strategy: str | None = None  # kernel strategy (ancfgen.strategies); None: the measured default
    specialize: tuple[str, ...] = ()  # "quadrature" and/or "section" | "all" (ancfgen.specialize)


@dataclass(frozen=True)
class Fix:
    node: int
    coordinates: tuple[str, ...]  # "r" (all components) or "r_x.y" (one component)


@dataclass(frozen=True)
class Force:
    node: int
    value: tuple[float, ...]
    vector: str = "r"


@dataclass(frozen=True)
class Moment:
    node: int
    value: float
    vector: str = "r_x"


@dataclass(frozen=True)
class Gravity:
    g: tuple[float, ...]


@dataclass(frozen=True)
class Body:
    """A planar rigid body (x, y, theta): a uniform rectangular plate (``shape = "rectangle"``: length along
    the body x axis, height, thickness, density) or explicit ``mass`` and ``inertia`` (polar, about the
    centre of mass). ``position`` is the centre of mass, ``angle`` the initial orientation in degrees."""

    name: str
    position: tuple[float, ...]
    angle: float = 0.0  # degrees
    shape: str | None = None  # "rectangle", or None: explicit mass and inertia
    length: float | None = None
    height: float | None = None
    thickness: float | None = None
    density: float | None = None
    mass: float | None = None
    inertia: float | None = None

    def rigid_body(self) -> RigidBody2D:
        theta = math.radians(self.angle)
        if self.shape == "rectangle":
            return RigidBody2D.rectangle(self.length, self.height, self.thickness, self.density,
                                         tuple(self.position), theta)
        return RigidBody2D(self.mass, self.inertia, tuple(self.position), theta)


@dataclass(frozen=True)
class Sensor:
    """A nodal vector (``node``, ``vector``) or a rigid body's coordinates (``body``)."""

    name: str
    node: int | None = None
    vector: str = "r"
    body: str | None = None


@dataclass(frozen=True)
class Pin:
    """Node position held at its reference position (or ``at``), or joined to ``to_node``."""

    node: int
    to_node: int | None = None
    at: tuple[float, ...] | None = None


@dataclass(frozen=True)
class Clamp:
    """Position and every gradient of the node held at their reference values."""

    node: int


@dataclass(frozen=True)
class RheonomicClamp:
    """Clamp to a hub at the node's reference position that turns by angle(t)."""

    node: int
    angle: Profile


@dataclass(frozen=True)
class TransverseFibres:
    """|r_y| = 1 at the nodes (None: every node)."""

    nodes: tuple[int, ...] | None = None


@dataclass(frozen=True)
class Prescribe:
    """One coordinate: value (default its reference value) + motion(t). The coordinate is a nodal one
    (``node``, ``vector``, ``component``) or one of a rigid body's (``body``, ``coordinate`` = x, y or
    theta; theta's value in radians)."""

    node: int | None
    vector: str = "r"
    component: str = "x"
    value: float | None = None
    motion: Profile | None = None
    body: str | None = None
    coordinate: str | None = None


@dataclass(frozen=True)
class BodyPin:
    """The body point ``point`` (body frame, from the centre of mass) pinned to node ``node``, or to the
    ground at ``at`` (default: where the point starts)."""

    body: str
    point: tuple[float, ...]
    node: int | None = None
    at: tuple[float, ...] | None = None


@dataclass(frozen=True)
class BodyClamp:
    """The body point pinned to ``node``, and the node's gradients held at the angles they have in the body
    frame at the start (r_x; r_y too for a fully parameterized element)."""

    body: str
    point: tuple[float, ...]
    node: int


@dataclass(frozen=True)
class BodyDrive:
    """The body's angle: its initial angle + angle(t)."""

    body: str
    angle: Profile


_BODY_SIZES = ("length", "height", "thickness", "density")
Joint = Pin | Clamp | RheonomicClamp | TransverseFibres | Prescribe | BodyPin | BodyClamp | BodyDrive
BODY_COORDINATES = ("x", "y", "theta")


@dataclass(frozen=True)
class Initial:
    """Rigid initial motion: velocity + angular_velocity x (r - center)."""

    angular_velocity: float = 0.0
    center: tuple[float, ...] = (0.0, 0.0)
    velocity: tuple[float, ...] = (0.0, 0.0)


@dataclass(frozen=True)
class DynamicAnalysis(DynamicSettings):
    """[solver] kind = "dynamic": the integrator's settings, and how often a step is written."""

    output_every: int = 1  # steps between the rows of timeseries.csv


@dataclass(frozen=True)
class EigenAnalysis:
    """[solver] kind = "eigen": the lowest ``modes`` natural modes about the reference or the static state."""

    modes: int = 6
    about: str = "reference"  # or "static": linearize about the static equilibrium under the scene's loads
    static: StaticSettings = field(default_factory=StaticSettings)


Analysis = StaticSettings | DynamicAnalysis | EigenAnalysis


@dataclass(frozen=True)
class Output:
    folder: str | None = None
    plot: bool = True
    vtu_every: int | None = None  # records between VTU frames; None: at most ~200 frames; 0: none


@dataclass(frozen=True)
class Scene:
    name: str
    geometry: Line | Arc
    elements: int
    element: ElementChoice
    material: Material
    section: Section
    fixes: tuple[Fix, ...] = ()
    bodies: tuple[Body, ...] = ()
    loads: tuple[Force | Moment | Gravity, ...] = ()
    sensors: tuple[Sensor, ...] = ()
    joints: tuple[Joint, ...] = ()
    initial: Initial | None = None
    solver: Analysis = field(default_factory=StaticSettings)
    output: Output = field(default_factory=Output)
    description: str = ""
    source: str = "<python>"

    @property
    def n_nodes(self) -> int:
        """Nodes of the line mesh: elements (nodes per element - 1) + 1."""
        try:
            per = variant_info(self.element.variant).n_nodes - 1
        except KeyError:  # an unknown variant is reported by validate()
            per = 1
        return self.elements * per + 1

    @property
    def kind(self) -> str:
        """The analysis: "static", "dynamic" or "eigen"."""
        if isinstance(self.solver, DynamicAnalysis):
            return "dynamic"
        return "eigen" if isinstance(self.solver, EigenAnalysis) else "static"

    def node_index(self, node: int) -> int:
        return node % self.n_nodes

    def body_index(self, name: str) -> int:
        """The position of the body called ``name`` in ``bodies`` (and in Assembly.bodies)."""
        return [b.name for b in self.bodies].index(name)

    @classmethod
    def from_toml(cls, path: str | Path) -> Scene:
        path = Path(path)
        try:
            data = tomllib.loads(path.read_text())
        except FileNotFoundError:
            raise SceneError(f"{path}: no such scene file") from None
        except tomllib.TOMLDecodeError as err:
            raise SceneError(f"{path}: not valid TOML: {err}") from None
        return cls.from_dict(data, source=str(path))

    @classmethod
    def from_dict(cls, data: dict, source: str = "<dict>") -> Scene:
        scene = _Reader(source).scene(data)
        scene.validate()
        return scene

    def validate(self) -> None:
        """Check the values that need the whole scene (node ranges, vector names, option values)."""
        err = _Reader(self.source).fail
        if self.element.variant not in available_variants():
            err("element.variant", f"unknown variant {self.element.variant!r}; known: {available_variants()}")
        meta = variant_info(self.element.variant)
        vectors = list(meta.vector_names)
        comps = meta.components  # e.g. x, y, theta for a GEB node
        rotation = "theta" in comps  # the node's angle is a coordinate: moments act on it
        try:
            chosen = meta.complete_options(self.element.options)
        except OptionError as why:
            err(f"element.options.{why.key}", why.reason)
        flavor = meta.flavor(chosen)
        # an option set that is not prebuilt is compiled on demand (ancfgen.kernels.cache) when the element is
        # made; its terms are among those of the prebuilt flavors (a term whose density vanishes is dropped)
        terms = ({t.name: len(meta.directions) for t in flavor.terms} if flavor is not None else meta.term_names())
        for key, value in self.element.quadrature.items():
            if key not in terms:
                err(f"element.quadrature.{key}", f"unknown term; terms of {self.element.variant}: {list(terms)}")
            vals = [value] * terms[key] if isinstance(value, int) else value
            if not (isinstance(vals, list) and len(vals) == terms[key]
                    and all(isinstance(v, int) and not isinstance(v, bool) and 1 <= v <= 20 for v in vals)):
                err(f"element.quadrature.{key}", f"expected {terms[key]} integer(s) in 1..20, got {value!r}")
        if self.elements < 1:
            err("mesh.elements", f"must be >= 1, got {self.elements}")
        if self.geometry.length <= 0:
            err("geometry", "the beam line has zero length")
        if isinstance(self.geometry, Line) and len(self.geometry.start) != meta.dim:
            err("geometry.start", f"{self.element.variant} is {meta.dim}D: start and end need {meta.dim} "
                f"coordinates, got {len(self.geometry.start)}")
        if "H" in meta.params and self.section.shape != "rectangle":  # continuum beams: height, thickness
            err("section.shape", f"{self.element.variant} needs a rectangular section")

        def node(key: str, n: int | None) -> None:
            if n is None:
                err(key, "missing value")
            if not -self.n_nodes <= n < self.n_nodes:
                err(key, f"node {n} out of range: the mesh has {self.n_nodes} nodes (0..{self.n_nodes - 1})")

        def vector(key: str, v: str) -> None:
            if v not in vectors:
                err(key, f"{v!r} is not a nodal vector of {self.element.variant}; known: {vectors}")

        for i, fx in enumerate(self.fixes):
            node(f"fix[{i}].node", fx.node)
            for c in fx.coordinates:
                name, _, comp = c.partition(".")
                vector(f"fix[{i}].coordinates", name)
                if comp and comp not in comps:
                    err(f"fix[{i}].coordinates", f"{c!r}: component must be one of {list(comps)}")
        for i, ld in enumerate(self.loads):
            if isinstance(ld, Gravity):
                if len(ld.g) != meta.dim:
                    err(f"load[{i}].g", f"expected {meta.dim} components")
                continue
            node(f"load[{i}].node", ld.node)
            if isinstance(ld, Moment) and rotation:
                if ld.vector not in ("r_x", vectors[0]):  # r_x: the default
                    err(f"load[{i}].vector", f"a moment on {self.element.variant} acts on the rotation angle "
                        f"theta of {vectors[0]!r}; give vector = {vectors[0]!r} or none")
                continue
            vector(f"load[{i}].vector", ld.vector)
            if isinstance(ld, Force) and len(ld.value) != meta.dim:
                err(f"load[{i}].value", f"expected {meta.dim} components, got {len(ld.value)}")
            if isinstance(ld, Moment) and meta.dim != 2:
                err(f"load[{i}].kind", "nodal moments are planar; spatial elements take forces on gradients")
            if isinstance(ld, Moment) and ld.vector == "r":
                err(f"load[{i}].vector", "a moment acts through a gradient vector (r_x or r_y), not r")
        body = self._validate_bodies(err, meta)
        names = set()
        for i, sn in enumerate(self.sensors):
            if (sn.node is None) == (sn.body is None):
                err(f"sensor[{i}]", "give either node (with vector) or body, not both" if sn.node is not None
                    else "missing value: give node (with vector) or body")
            if sn.body is not None:
                body(f"sensor[{i}].body", sn.body)
                if sn.vector != "r":
                    err(f"sensor[{i}].vector", "a body sensor reports the body's (x, y, theta); no vector")
            else:
                node(f"sensor[{i}].node", sn.node)
                vector(f"sensor[{i}].vector", sn.vector)
            if sn.name in names:
                err(f"sensor[{i}].name", f"duplicate sensor name {sn.name!r}")
            names.add(sn.name)
        self._validate_analysis(err, node, vector, comps, meta, body)

    def _validate_bodies(self, err, meta):
        """Check the [[body]] tables; returns the check of a body name used by a joint or sensor."""
        names = []
        for i, b in enumerate(self.bodies):
            key = f"body[{i}]"
            if not b.name:
                err(f"{key}.name", "must not be empty")
            if b.name in names:
                err(f"{key}.name", f"duplicate body name {b.name!r}")
            names.append(b.name)
            if meta.dim != 2:
                err(key, f"rigid bodies are planar (x, y, theta); {self.element.variant} is not")
            if len(b.position) != 2:
                err(f"{key}.position", f"expected 2 components, got {len(b.position)}")
            for name in ("angle", *_BODY_SIZES, "mass", "inertia"):
                value = getattr(b, name)
                if value is not None and not (isinstance(value, int | float) and math.isfinite(value)):
                    err(f"{key}.{name}", f"must be a finite number, got {value!r}")
            if b.shape == "rectangle":
                for name in _BODY_SIZES:
                    if getattr(b, name) is None:
                        err(f"{key}.{name}", "missing value (a rectangle needs length, height, thickness "
                            "and density)")
                    if not getattr(b, name) > 0:
                        err(f"{key}.{name}", f"must be > 0, got {getattr(b, name)}")
                for name in ("mass", "inertia"):
                    if getattr(b, name) is not None:
                        err(f"{key}.{name}", "a rectangle's mass properties follow from its dimensions and "
                            "density; give either shape = 'rectangle' or mass and inertia")
            elif b.shape is None:
                for name in ("mass", "inertia"):
                    if getattr(b, name) is None:
                        err(f"{key}.{name}", "missing value: give shape = 'rectangle' (length, height, "
                            "thickness, density) or mass and inertia")
                    if not getattr(b, name) > 0:
                        err(f"{key}.{name}", f"must be > 0, got {getattr(b, name)}")
                for name in _BODY_SIZES:
                    if getattr(b, name) is not None:
                        err(f"{key}.{name}", "only a shape = 'rectangle' body has dimensions")
            else:
                err(f"{key}.shape", f"must be 'rectangle' (or no shape, with mass and inertia), got {b.shape!r}")
        if self.bodies and self.kind != "dynamic":
            err("body", f"rigid bodies need a dynamic analysis, this one is {self.kind!r} (a static scene "
                "holds coordinates with [[fix]] only, which cannot hold a body; the eigen analysis takes the "
                "ANCF mesh only)")

        def body(key: str, name) -> None:
            if name not in names:
                err(key, f"unknown body {name!r}; bodies: {names}")

        return body

    def _validate_analysis(self, err, node, vector, comps, meta, body) -> None:
        kind = self.kind
        if kind == "dynamic":
            _check_dynamic(self.solver, err)
        if kind == "eigen":
            if self.solver.modes < 1:
                err("solver.modes", f"must be >= 1, got {self.solver.modes}")
            if self.solver.about not in ("reference", "static"):
                err("solver.about", f"must be 'reference' or 'static', got {self.solver.about!r}")
        if kind != "static" and self.material.rho <= 0:
            err("material.rho", f"a {kind} analysis needs a mass: rho must be > 0, got {self.material.rho}")
        if self.joints and kind == "static":
            err("joint", "joints are for dynamic and eigen analyses; hold coordinates of a static scene "
                "with [[fix]]")
        if self.joints and kind == "eigen" and self.solver.about == "static":
            err("joint", "the static solve of about = 'static' handles [[fix]] only, not joints")
        if self.initial is not None and kind != "dynamic":
            err("initial", f"an initial velocity needs a dynamic analysis, this one is {kind!r}")
        if self.output.vtu_every is not None and kind != "dynamic":
            err("output.vtu_every", "only a dynamic analysis writes VTU frames")
        for i, jt in enumerate(self.joints):
            key = f"joint[{i}]"
            if isinstance(jt, BodyPin | BodyClamp | BodyDrive):
                body(f"{key}.body", jt.body)
                if not isinstance(jt, BodyDrive):
                    if len(jt.point) != 2:
                        err(f"{key}.point", f"expected 2 components, got {len(jt.point)}")
                    if jt.node is not None:
                        node(f"{key}.node", jt.node)
                if isinstance(jt, BodyPin):
                    if jt.node is not None and jt.at is not None:
                        err(key, "give either node or at, not both")
                    if jt.at is not None and len(jt.at) != 2:
                        err(f"{key}.at", f"expected 2 components, got {len(jt.at)}")
                continue
            if isinstance(jt, Prescribe) and jt.body is not None:
                body(f"{key}.body", jt.body)
                if jt.node is not None:
                    err(key, "give either node (with vector and component) or body (with coordinate), "
                        "not both")
                if jt.coordinate not in BODY_COORDINATES:
                    err(f"{key}.coordinate", f"must be one of {list(BODY_COORDINATES)}, got {jt.coordinate!r}")
                continue
            if isinstance(jt, Prescribe) and jt.coordinate is not None:
                err(f"{key}.coordinate", "a body coordinate needs body = <name>; a nodal one is given by node, "
                    "vector and component")
            if isinstance(jt, TransverseFibres):
                if "r_y" not in [v for v, _ in meta.node_vectors]:
                    err(f"{key}.kind", f"transverse_fibres needs the gradient r_y, which "
                        f"{self.element.variant} has not")
                for n in jt.nodes or ():
                    node(f"{key}.nodes", n)
                continue
            node(f"{key}.node", jt.node)
            if isinstance(jt, Pin):
                if jt.to_node is not None:
                    node(f"{key}.to_node", jt.to_node)
                    if self.node_index(jt.to_node) == self.node_index(jt.node):
                        err(f"{key}.to_node", "a node cannot be pinned to itself")
                if jt.at is not None and len(jt.at) != meta.dim:
                    err(f"{key}.at", f"expected {meta.dim} components, got {len(jt.at)}")
            elif isinstance(jt, RheonomicClamp) and meta.dim != 2:
                err(f"{key}.kind", "the rheonomic clamp is planar")
            elif isinstance(jt, Prescribe):
                vector(f"{key}.vector", jt.vector)
                if jt.component not in comps:
                    err(f"{key}.component", f"must be one of {list(comps)}, got {jt.component!r}")
        if self.initial is not None:
            for name in ("center", "velocity"):
                if len(getattr(self.initial, name)) != meta.dim:
                    err(f"initial.{name}", f"expected {meta.dim} components")


class _Reader:
    """Typed access to the TOML tables, with errors that name the file and the key."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, key: str, why: str):
        raise SceneError(f"{self.source}: [{key}] {why}")

    def table(self, data: dict, key: str, required: bool = True) -> dict:
        value = data.get(key.rsplit(".", 1)[-1])
        if value is None:
            if required:
                self.fail(key, "missing table")
            return {}
        if not isinstance(value, dict):
            self.fail(key, "must be a table")
        return value

    def only(self, data: dict, key: str, allowed: set[str]) -> None:
        extra = set(data) - allowed
        if extra:
            self.fail(key, f"unknown key(s) {sorted(extra)}; allowed: {sorted(allowed)}")

    def number(self, data: dict, key: str, default=None, positive=False, low=None, high=None) -> float:
        name = key.rsplit(".", 1)[-1]
        if name not in data:
            if default is None:
                self.fail(key, "missing value")
            return default
        v = data[name]
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            self.fail(key, f"must be a finite number, got {v!r}")
        if positive and v <= 0:
            self.fail(key, f"must be > 0, got {v}")
        if low is not None and not v > low or high is not None and not v < high:
            self.fail(key, f"must lie in ({low}, {high}), got {v}")
        return float(v)

    def integer(self, data: dict, key: str, default=None) -> int:
        name = key.rsplit(".", 1)[-1]
        if name not in data:
            if default is None:
                self.fail(key, "missing value")
            return default
        v = data[name]
        if isinstance(v, bool) or not isinstance(v, int):
            self.fail(key, f"must be an integer, got {v!r}")
        return v

    def string(self, data: dict, key: str, default=None) -> str:
        name = key.rsplit(".", 1)[-1]
        v = data.get(name, default)
        if not isinstance(v, str):
            self.fail(key, "missing value" if v is None else f"must be a string, got {v!r}")
        return v

    def vector(self, data: dict, key: str, n: int | None = None) -> tuple[float, ...]:
        name = key.rsplit(".", 1)[-1]
        v = data.get(name)
        if not isinstance(v, list) or not v or not all(
                isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x) for x in v):
            self.fail(key, "missing value" if v is None else f"must be a list of numbers, got {v!r}")
        if n is not None and len(v) != n:
            self.fail(key, f"expected {n} components, got {len(v)}")
        return tuple(float(x) for x in v)

    def scene(self, d: dict) -> Scene:
        self.only(d, "scene", {"name", "description", "geometry", "mesh", "element", "material", "section",
                               "fix", "body", "load", "sensor", "joint", "initial", "solver", "output"})
        return Scene(
            name=self.string(d, "name"),
            description=self.string(d, "description", ""),
            geometry=self.geometry(self.table(d, "geometry")),
            elements=self._mesh(self.table(d, "mesh")),
            element=self.element(self.table(d, "element")),
            material=self.material(self.table(d, "material")),
            section=self.section(self.table(d, "section")),
            fixes=tuple(self.fix(t, f"fix[{i}]") for i, t in enumerate(self.array(d, "fix"))),
            bodies=tuple(self.body(t, f"body[{i}]") for i, t in enumerate(self.array(d, "body"))),
            loads=tuple(self.load(t, f"load[{i}]") for i, t in enumerate(self.array(d, "load"))),
            sensors=tuple(self.sensor(t, f"sensor[{i}]") for i, t in enumerate(self.array(d, "sensor"))),
            joints=tuple(self.joint(t, f"joint[{i}]") for i, t in enumerate(self.array(d, "joint"))),
            initial=self.initial(d),
            solver=self.solver(self.table(d, "solver", required=False)),
            output=self.output(self.table(d, "output", required=False)),
            source=self.source,
        )

    def array(self, d: dict, key: str) -> list[dict]:
        v = d.get(key, [])
        if not isinstance(v, list) or not all(isinstance(t, dict) for t in v):
            self.fail(key, "must be an array of tables ([[" + key + "]])")
        return v

    def geometry(self, g: dict) -> Line | Arc:
        kind = self.string(g, "geometry.kind")
        if kind == "line":
            self.only(g, "geometry", {"kind", "start", "end", "up"})
            start = self.vector(g, "geometry.start")
            if len(start) not in (2, 3):
                self.fail("geometry.start", f"expected 2 or 3 components, got {len(start)}")
            up = self.vector(g, "geometry.up", 3) if "up" in g else (0.0, 0.0, 1.0)
            return Line(start, self.vector(g, "geometry.end", len(start)), up)
        if kind == "arc":
            self.only(g, "geometry", {"kind", "center", "radius", "start_angle", "end_angle"})
            arc = Arc(self.vector(g, "geometry.center", 2), self.number(g, "geometry.radius", positive=True),
                      self.number(g, "geometry.start_angle"), self.number(g, "geometry.end_angle"))
            if arc.start_angle == arc.end_angle:
                self.fail("geometry.end_angle", "must differ from start_angle")
            return arc
        self.fail("geometry.kind", f"must be 'line' or 'arc', got {kind!r}")

    def _mesh(self, m: dict) -> int:
        self.only(m, "mesh", {"elements"})
        n = self.integer(m, "mesh.elements")
        if n < 1:
            self.fail("mesh.elements", f"must be >= 1, got {n}")
        return n

    def element(self, e: dict) -> ElementChoice:
        self.only(e, "element", {"variant", "options", "quadrature", "strategy", "specialize"})
        variant = self.string(e, "element.variant")
        if variant not in available_variants():
            self.fail("element.variant", f"unknown variant {variant!r}; known: {available_variants()}")
        options = self.table(e, "element.options", required=False)
        for k, v in options.items():
            if not isinstance(v, str):
                self.fail(f"element.options.{k}", f"must be a string, got {v!r}")
        quadrature = self.table(e, "element.quadrature", required=False)
        strategy = e.get("strategy")
        if strategy is not None and strategy not in STRATEGIES:
            self.fail("element.strategy", f"{strategy!r} is not one of {list(STRATEGIES)}")
        specialize = e.get("specialize", [])
        if not (isinstance(specialize, list) and all(isinstance(w, str) for w in specialize)
                and set(specialize) <= {"quadrature", "section", "all"}
                and len(set(specialize)) == len(specialize) and not {"section", "all"} <= set(specialize)):
            self.fail("element.specialize", f"expected a list of 'quadrature' and one of 'section' or 'all', "
                      f"got {specialize!r}")
        if specialize and strategy not in (None, "quadrature"):
            self.fail("element.specialize", f"specialized kernels use the quadrature strategy, not {strategy!r}")
        return ElementChoice(variant, dict(options), dict(quadrature), strategy, tuple(specialize))

    def material(self, m: dict) -> Material:
        self.only(m, "material", {"E", "nu", "rho"})
        return Material(E=self.number(m, "material.E", positive=True),
                        nu=self.number(m, "material.nu", default=0.0, low=-1.0, high=0.5),
                        rho=self._density(m))

    def _density(self, m: dict) -> float:
        rho = self.number(m, "material.rho", default=0.0)
        if rho < 0:
            self.fail("material.rho", f"must be >= 0, got {rho}")
        return rho

    def section(self, s: dict) -> Section:
        """Optional shear_factor: k_s of the shear-deformable variants (default: Cowper's for the material)."""
        shape = self.string(s, "section.shape")
        k = self.number(s, "section.shear_factor", default=math.nan)
        k = None if math.isnan(k) else self.number(s, "section.shear_factor", positive=True)
        if shape == "rectangle":
            self.only(s, "section", {"shape", "height", "width", "shear_factor"})
            return Section("rectangle", height=self.number(s, "section.height", positive=True),
                           width=self.number(s, "section.width", positive=True), shear_factor=k)
        if shape == "circle":
            self.only(s, "section", {"shape", "diameter", "shear_factor"})
            return Section("circle", diameter=self.number(s, "section.diameter", positive=True), shear_factor=k)
        self.fail("section.shape", f"must be 'rectangle' or 'circle', got {shape!r}")

    def fix(self, t: dict, key: str) -> Fix:
        self.only(t, key, {"node", "coordinates"})
        coords = t.get("coordinates")
        if not isinstance(coords, list) or not coords or not all(isinstance(c, str) for c in coords):
            self.fail(f"{key}.coordinates", "must be a non-empty list of names like 'r' or 'r_x.y'")
        return Fix(self.integer(t, f"{key}.node"), tuple(coords))

    def load(self, t: dict, key: str) -> Force | Moment | Gravity:
        kind = self.string(t, f"{key}.kind")
        if kind == "force":
            self.only(t, key, {"kind", "node", "value", "vector"})
            return Force(self.integer(t, f"{key}.node"), self.vector(t, f"{key}.value"),
                         self.string(t, f"{key}.vector", "r"))
        if kind == "moment":
            self.only(t, key, {"kind", "node", "value", "vector"})
            return Moment(self.integer(t, f"{key}.node"), self.number(t, f"{key}.value"),
                          self.string(t, f"{key}.vector", "r_x"))
        if kind == "gravity":
            self.only(t, key, {"kind", "g"})
            return Gravity(self.vector(t, f"{key}.g"))
        self.fail(f"{key}.kind", f"must be 'force', 'moment' or 'gravity', got {kind!r}")

    def body(self, t: dict, key: str) -> Body:
        shape = t.get("shape")
        if "shape" in t:
            shape = self.string(t, f"{key}.shape")
            if shape != "rectangle":
                self.fail(f"{key}.shape", f"must be 'rectangle' (or no shape, with mass and inertia), "
                          f"got {shape!r}")
            self.only(t, key, {"name", "shape", *_BODY_SIZES, "position", "angle"})
            sizes = {n: self.number(t, f"{key}.{n}", positive=True) for n in _BODY_SIZES}
            masses = {}
        else:
            self.only(t, key, {"name", "mass", "inertia", "position", "angle"})
            sizes = {}
            masses = {n: self.number(t, f"{key}.{n}", positive=True) for n in ("mass", "inertia")}
        return Body(self.string(t, f"{key}.name"), self.vector(t, f"{key}.position", 2),
                    self.number(t, f"{key}.angle", default=0.0), shape, **sizes, **masses)

    def sensor(self, t: dict, key: str) -> Sensor:
        if "body" in t:
            self.only(t, key, {"name", "body"})
            return Sensor(self.string(t, f"{key}.name"), body=self.string(t, f"{key}.body"))
        self.only(t, key, {"name", "node", "vector"})
        if "node" not in t:
            self.fail(f"{key}.node", "missing value: give node (with vector) or body")
        return Sensor(self.string(t, f"{key}.name"), self.integer(t, f"{key}.node"),
                      self.string(t, f"{key}.vector", "r"))

    def solver(self, s: dict) -> Analysis:
        kind = s.get("kind", "static")
        if kind == "dynamic":
            return self.dynamic(s)
        if kind == "eigen":
            return self.eigen(s)
        if kind != "static":
            self.fail("solver.kind", f"must be 'static', 'dynamic' or 'eigen', got {kind!r}")
        return self.static(s, {"kind"})

    def static(self, s: dict, extra: set[str]) -> StaticSettings:
        names = {f.name for f in fields(StaticSettings)}
        self.only(s, "solver", names | extra)
        values = {}
        for f in fields(StaticSettings):
            if f.name in s:
                read = self.integer if isinstance(f.default, int) else self.number
                values[f.name] = read(s, f"solver.{f.name}")
        settings = StaticSettings(**values)
        try:
            settings.validate()
        except ValueError as err:
            self.fail("solver", str(err).removeprefix("solver: "))
        return settings

    def eigen(self, s: dict) -> EigenAnalysis:
        modes = self.integer(s, "solver.modes", 6)
        about = self.string(s, "solver.about", "reference")
        static = self.static({k: v for k, v in s.items() if k not in ("kind", "modes", "about")}, set())
        return EigenAnalysis(modes, about, static)

    def dynamic(self, s: dict) -> DynamicAnalysis:
        """Every field of DynamicAnalysis (so of ancfgen.dynamics.DynamicSettings), read by its type."""
        specs = fields(DynamicAnalysis)
        self.only(s, "solver", {f.name for f in specs} | {"kind"})
        values = {}
        for f in specs:
            key, kind = f"solver.{f.name}", str(f.type)
            required = f.default is MISSING and f.default_factory is MISSING
            if f.name not in s:
                if required:
                    self.fail(key, "missing value")
                continue
            if kind == "bool":
                if not isinstance(s[f.name], bool):
                    self.fail(key, f"must be true or false, got {s[f.name]!r}")
                values[f.name] = s[f.name]
            elif kind == "int":
                values[f.name] = self.integer(s, key)
            elif kind == "str":
                values[f.name] = self.string(s, key)
            else:  # float, float | None
                values[f.name] = self.number(s, key)
        return DynamicAnalysis(**values)

    def profile(self, d: dict, key: str) -> Profile:
        p = self.table(d, key)
        kind = self.string(p, f"{key}.kind")
        if kind not in PROFILE_KINDS:
            self.fail(f"{key}.kind", f"unknown profile {kind!r}; known: {sorted(PROFILE_KINDS)}")
        cls, params = PROFILE_KINDS[kind]
        self.only(p, key, {"kind", *params})
        return cls(**{name: self.number(p, f"{key}.{name}", positive=positive)
                      for name, positive in params.items()})

    def joint(self, t: dict, key: str) -> Joint:
        kind = self.string(t, f"{key}.kind")
        if kind == "pin":
            self.only(t, key, {"kind", "node", "to_node", "at"})
            if "to_node" in t and "at" in t:
                self.fail(key, "give either to_node or at, not both")
            return Pin(self.integer(t, f"{key}.node"),
                       self.integer(t, f"{key}.to_node") if "to_node" in t else None,
                       self.vector(t, f"{key}.at") if "at" in t else None)
        if kind == "clamp":
            self.only(t, key, {"kind", "node"})
            return Clamp(self.integer(t, f"{key}.node"))
        if kind == "rheonomic_clamp":
            self.only(t, key, {"kind", "node", "angle"})
            return RheonomicClamp(self.integer(t, f"{key}.node"), self.profile(t, f"{key}.angle"))
        if kind == "transverse_fibres":
            self.only(t, key, {"kind", "nodes"})
            nodes = t.get("nodes", "all")
            if nodes == "all":
                return TransverseFibres(None)
            if not (isinstance(nodes, list) and nodes
                    and all(isinstance(n, int) and not isinstance(n, bool) for n in nodes)):
                self.fail(f"{key}.nodes", f"must be 'all' or a non-empty list of node indices, got {nodes!r}")
            return TransverseFibres(tuple(nodes))
        if kind == "prescribe":
            value = self.number(t, f"{key}.value") if "value" in t else None
            motion = self.profile(t, f"{key}.motion") if "motion" in t else None
            if "body" in t:
                if "node" in t:
                    self.fail(key, "give either node (with vector and component) or body (with coordinate), "
                              "not both")
                self.only(t, key, {"kind", "body", "coordinate", "value", "motion"})
                return Prescribe(None, value=value, motion=motion, body=self.string(t, f"{key}.body"),
                                 coordinate=self.string(t, f"{key}.coordinate"))
            self.only(t, key, {"kind", "node", "vector", "component", "value", "motion"})
            return Prescribe(self.integer(t, f"{key}.node"), self.string(t, f"{key}.vector", "r"),
                             self.string(t, f"{key}.component"), value, motion)
        if kind == "body_pin":
            self.only(t, key, {"kind", "body", "point", "node", "at"})
            if "node" in t and "at" in t:
                self.fail(key, "give either node or at, not both")
            return BodyPin(self.string(t, f"{key}.body"), self.vector(t, f"{key}.point", 2),
                           self.integer(t, f"{key}.node") if "node" in t else None,
                           self.vector(t, f"{key}.at", 2) if "at" in t else None)
        if kind == "body_clamp":
            self.only(t, key, {"kind", "body", "point", "node"})
            return BodyClamp(self.string(t, f"{key}.body"), self.vector(t, f"{key}.point", 2),
                             self.integer(t, f"{key}.node"))
        if kind == "body_drive":
            self.only(t, key, {"kind", "body", "angle"})
            return BodyDrive(self.string(t, f"{key}.body"), self.profile(t, f"{key}.angle"))
        self.fail(f"{key}.kind", f"must be 'pin', 'clamp', 'rheonomic_clamp', 'transverse_fibres', "
                  f"'prescribe', 'body_pin', 'body_clamp' or 'body_drive', got {kind!r}")

    def initial(self, d: dict) -> Initial | None:
        if "initial" not in d:
            return None
        t = self.table(d, "initial")
        self.only(t, "initial", {"angular_velocity", "center", "velocity"})
        return Initial(self.number(t, "initial.angular_velocity", default=0.0),
                       self.vector(t, "initial.center") if "center" in t else (0.0, 0.0),
                       self.vector(t, "initial.velocity") if "velocity" in t else (0.0, 0.0))

    def output(self, o: dict) -> Output:
        self.only(o, "output", {"folder", "plot", "vtu_every"})
        plot = o.get("plot", True)
        if not isinstance(plot, bool):
            self.fail("output.plot", f"must be true or false, got {plot!r}")
        folder = o.get("folder")
        if folder is not None and not isinstance(folder, str):
            self.fail("output.folder", f"must be a string, got {folder!r}")
        vtu_every = self.integer(o, "output.vtu_every") if "vtu_every" in o else None
        if vtu_every is not None and vtu_every < 0:
            self.fail("output.vtu_every", f"must be >= 0 (0: no VTU frames), got {vtu_every}")
        return Output(folder, plot, vtu_every)


# the admissible strings of the dynamic settings
DYNAMIC_CHOICES = {"scheme": ("generalized_alpha", "newmark", "hht"), "newton": ("full", "modified")}


def _check_dynamic(sv: DynamicAnalysis, err) -> None:
    """The values of a dynamic analysis (types are the reader's business)."""
    for name in ("t_end", "h", "tol_increment", "tol_constraint", "h_min"):
        value = getattr(sv, name, None)
        if value is not None and not value > 0:
            err(f"solver.{name}", f"must be > 0, got {value}")
    if sv.h > sv.t_end:
        err("solver.h", f"must be <= t_end = {sv.t_end}, got {sv.h}")
    if sv.h_min is not None and sv.h_min > sv.h:
        err("solver.h_min", f"must be <= h = {sv.h}, got {sv.h_min}")
    if not 0 <= sv.rho_inf <= 1:
        err("solver.rho_inf", f"must lie in [0, 1], got {sv.rho_inf}")
    for name, low in (("max_iterations", 1), ("output_every", 1), ("easy_iterations", 0)):
        if getattr(sv, name) < low:
            err(f"solver.{name}", f"must be >= {low}, got {getattr(sv, name)}")
    if sv.growth < 1:
        err("solver.growth", f"must be >= 1, got {sv.growth}")
    for name in ("rayleigh_mass", "rayleigh_stiffness"):
        if getattr(sv, name, 0.0) < 0:
            err(f"solver.{name}", f"must be >= 0, got {getattr(sv, name)}")
    if not 0 < sv.modified_contraction <= 1:
        err("solver.modified_contraction", f"must lie in (0, 1], got {sv.modified_contraction}")
    for name, choices in DYNAMIC_CHOICES.items():
        if getattr(sv, name) not in choices:
            err(f"solver.{name}", f"must be one of {list(choices)}, got {getattr(sv, name)!r}")
    try:
        sv.parameters()
    except ValueError as why:
        err("solver", str(why).removeprefix("dynamics: "))
