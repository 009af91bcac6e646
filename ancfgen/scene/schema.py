"""Scenes: what to solve, from a TOML file or built in Python.

Every key of a scene file is declared once, as data, in the tables below (``SCHEMA``; the joints' keys in
their modules, ancfgen.scene.joints): its type, default, allowed values or range, unit and meaning. The
reader's checks and error messages come from them (ancfgen.scene.keys), and docs/scenes.md is generated
from them (``ancfgen docs``; ancfgen.scene.docs) -- read the schema there.

``Scene.from_toml`` / ``Scene.from_dict`` read and check a file; a Scene built in Python is checked by
``Scene.validate`` (the values that need the whole scene: node ranges, vector names, option values, bodies).
"""

from __future__ import annotations

import dataclasses
import math
import os
import tomllib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath, PureWindowsPath
from typing import Any, NoReturn

import numpy as np

from ancfgen.kernels.variants import OptionError, VariantInfo, available_variants, variant_info
from ancfgen.model.mesh import (
    LINE_SUPPORTS,
    SECTION_STIFFNESSES,
    Material,
    Section,
    material_problem,
    section_rule,
)
from ancfgen.model.profiles import LoadFactor, Ramp, Sine, SmoothStep, Step
from ancfgen.model.profiles import Table as TableFactor
from ancfgen.model.readouts import READOUT_QUANTITIES
from ancfgen.model.recovery import LINE, recovery_kind
from ancfgen.model.rigid import RigidBody2D
from ancfgen.model.rotation import rotation_kind
from ancfgen.model.strategies import STRATEGIES
from ancfgen.model.surface import (
    EDGES,
    SUPPORTS,
    SurfaceGeometry,
    annulus,
    cylinder,
    is_surface,
    rectangle,
    sphere,
)
from ancfgen.model.volume import FACES, VolumeGeometry, box, is_solid, lattice_step, ring_sector
from ancfgen.model.volume import SUPPORTS as FACE_SUPPORTS
from ancfgen.scene.checks import Checks
from ancfgen.scene.joints import Joint, kinds
from ancfgen.scene.keys import (
    BOOL,
    COUNTS,
    DIM,
    INTEGER,
    MATRIX,
    NODES,
    NUMBER,
    NUMBER_OR_VECTOR,
    REQUIRED,
    STRING,
    STRINGS,
    TABLE,
    VECTOR,
    Choice,
    Key,
    Reader,
    SceneError,
    Table,
    alternatives,
    keys_of,
)
from ancfgen.solvers.dynamics import DynamicSettings
from ancfgen.solvers.static import StaticSettings


# ---- the records -------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Line:
    """A straight beam line from ``start`` to ``end``."""

    start: tuple[float, ...]  # 2 coordinates, or 3 for spatial elements
    end: tuple[float, ...]
    up: tuple[float, ...] = (0.0, 0.0, 1.0)  # spatial elements: the direction of r_z

    @property
    def length(self) -> float:
        """|end - start|."""
        return math.dist(self.start, self.end)


Axes = tuple[tuple[float, ...], ...] | None  # the local x, y, z axes in global coordinates (None: the global ones)


@dataclass(frozen=True)
class Arc:
    """A circular arc from ``start_angle`` to ``end_angle`` (degrees): in the plane z = 0, or for spatial elements
    in the plane of the local x and y ``axes`` (ancfgen.model.mesh.arc_stations)."""

    center: tuple[float, ...]
    radius: float
    start_angle: float  # degrees
    end_angle: float
    axes: Axes = None

    @property
    def length(self) -> float:
        """radius |end_angle - start_angle| (in radians)."""
        return self.radius * math.radians(abs(self.end_angle - self.start_angle))


@dataclass(frozen=True)
class Helix:
    """A helix about the local z axis through ``center``, starting on the local x axis
    (ancfgen.model.mesh.helix_stations)."""

    radius: float
    pitch: float  # the rise per turn along the axis; < 0: left-handed
    turns: float
    center: tuple[float, ...] = (0.0, 0.0, 0.0)
    axes: Axes = None

    @property
    def length(self) -> float:
        """turns sqrt((2 pi radius)^2 + pitch^2)."""
        return self.turns * math.hypot(2 * math.pi * self.radius, self.pitch)


def _rotation(axes: Axes):
    """The rotation whose columns are ``axes`` (ancfgen.model.surface placements), None for the global axes."""
    return None if axes is None else [list(col) for col in zip(*axes)]


@dataclass(frozen=True)
class Rectangle:
    """A flat a x b rectangle, x along a and y along b (ancfgen.model.surface.rectangle)."""

    a: float
    b: float
    origin: tuple[float, ...] = (0.0, 0.0, 0.0)
    axes: Axes = None

    def surface(self) -> SurfaceGeometry:
        """The reference map of the surface mesh."""
        return rectangle(self.a, self.b, self.origin, _rotation(self.axes))


@dataclass(frozen=True)
class Annulus:
    """A flat annular sector: x along the inner rim (``angle`` degrees), y along the radius
    (ancfgen.model.surface.annulus)."""

    inner: float
    outer: float
    angle: float = 360.0  # degrees
    slit: bool = False
    origin: tuple[float, ...] = (0.0, 0.0, 0.0)
    axes: Axes = None

    def surface(self) -> SurfaceGeometry:
        """The reference map of the surface mesh."""
        return annulus(self.inner, self.outer, math.radians(self.angle), self.slit, self.origin,
                       _rotation(self.axes))


@dataclass(frozen=True)
class Cylinder:
    """A cylindrical patch about the local z axis: x the arc length around it, y along it
    (ancfgen.model.surface.cylinder)."""

    radius: float
    angle: float  # degrees
    length: float
    origin: tuple[float, ...] = (0.0, 0.0, 0.0)
    axes: Axes = None

    def surface(self) -> SurfaceGeometry:
        """The reference map of the surface mesh."""
        return cylinder(self.radius, math.radians(self.angle), self.length, self.origin, _rotation(self.axes))


@dataclass(frozen=True)
class Sphere:
    """A spherical zone about the local z axis: x along the parallels (``angle`` degrees of longitude), y along
    the meridians from the colatitude ``polar_hole`` to ``end`` (ancfgen.model.surface.sphere)."""

    radius: float
    angle: float  # degrees
    polar_hole: float  # degrees
    end: float = 90.0  # degrees (a hemisphere)
    origin: tuple[float, ...] = (0.0, 0.0, 0.0)
    axes: Axes = None

    def surface(self) -> SurfaceGeometry:
        """The reference map of the surface mesh."""
        return sphere(self.radius, math.radians(self.angle), math.radians(self.polar_hole), math.radians(self.end),
                      self.origin, _rotation(self.axes))


@dataclass(frozen=True)
class Box:
    """An a x b x c box, x along a, y along b, z along c (ancfgen.model.volume.box)."""

    a: float
    b: float
    c: float
    origin: tuple[float, ...] = (0.0, 0.0, 0.0)
    axes: Axes = None

    def volume(self) -> VolumeGeometry:
        """The reference map of the volume mesh."""
        return box(self.a, self.b, self.c, self.origin, _rotation(self.axes))


@dataclass(frozen=True)
class RingSector:
    """A curved bar: an annular sector extruded along the local z axis, x along the inner rim, y along z, z along
    the radius (ancfgen.model.volume.ring_sector)."""

    inner: float
    width: float
    height: float
    angle: float  # degrees
    origin: tuple[float, ...] = (0.0, 0.0, 0.0)
    axes: Axes = None

    def volume(self) -> VolumeGeometry:
        """The reference map of the volume mesh."""
        return ring_sector(self.inner, self.width, self.height, math.radians(self.angle), self.origin,
                           _rotation(self.axes))


SURFACES = (Rectangle, Annulus, Cylinder, Sphere)
SOLIDS = (Box, RingSector)
Geometry = Line | Arc | Helix | Rectangle | Annulus | Cylinder | Sphere | Box | RingSector


@dataclass(frozen=True)
class PlateSection:
    """[section] of a surface element: its thickness."""

    thickness: float


@dataclass(frozen=True)
class ElementChoice:
    """[element]: the variant, its options, quadrature, kernel strategy and specialization."""

    variant: str
    options: dict[str, str] = field(default_factory=dict)
    quadrature: dict[str, int | list[int]] = field(default_factory=dict)
    strategy: str | None = None  # kernel strategy (ancfgen.model.strategies); None: the measured default
    specialize: tuple[str, ...] = ()  # "quadrature" and/or "section" | "all" (ancfgen.kernels.specialize)


@dataclass(frozen=True)
class Fix:
    """[[fix]]: coordinates of a node held at their reference values: the listed ``coordinates``, and those of
    the support ``kind`` of a line mesh (ancfgen.model.mesh.support_coordinates), the union of both."""

    node: int
    coordinates: tuple[str, ...] = ()  # "r" (all components) or "r_x.y" (one component)
    kind: str | None = None  # "clamp", "pin" or "simple" (line meshes)


@dataclass(frozen=True)
class Support:
    """[[support]]: an edge of a surface mesh (ancfgen.model.surface.edge_dofs) or a face of a volume mesh
    (ancfgen.model.volume.face_dofs) held as ``kind`` says."""

    edge: str | None
    kind: str
    face: str | None = None


@dataclass(frozen=True)
class Force:
    """A nodal force on a nodal vector (on a gradient: a generalized force), at ``node`` or, on a surface, at
    the node nearest to the surface point ``at`` = (u, v)."""

    node: int | None
    value: tuple[float, ...]
    vector: str = "r"
    at: tuple[float, ...] | None = None
    profile: LoadFactor | None = None  # the time factor f(t) (dynamic analyses); None: 1
    name: str | None = None  # for [initial] static / released


@dataclass(frozen=True)
class Pressure:
    """A dead pressure on a surface mesh, along the reference normal or a fixed ``direction``
    (ancfgen.model.surface.pressure_load)."""

    value: float
    direction: tuple[float, ...] | None = None
    profile: LoadFactor | None = None
    name: str | None = None  # for [initial] static / released


@dataclass(frozen=True)
class EdgeLoad:
    """A dead line load (force per length) along an edge of a surface mesh (ancfgen.model.surface.edge_load)."""

    edge: str
    value: tuple[float, ...]
    profile: LoadFactor | None = None
    name: str | None = None  # for [initial] static / released


@dataclass(frozen=True)
class FaceLoad:
    """A dead load on a face of a volume mesh: a traction (force per reference area, fixed direction) and/or a
    pressure against the face's reference outward normal (ancfgen.model.volume.face_load)."""

    face: str
    traction: tuple[float, ...] | None = None
    pressure: float = 0.0
    profile: LoadFactor | None = None
    name: str | None = None  # for [initial] static / released


@dataclass(frozen=True)
class LineLoad:
    """A dead distributed load (force per reference length, fixed direction) along a line mesh, on all its
    elements or the listed ones (ancfgen.model.loads.line_load)."""

    value: tuple[float, ...]
    elements: tuple[int, ...] | None = None
    profile: LoadFactor | None = None
    name: str | None = None  # for [initial] static / released


@dataclass(frozen=True)
class Moment:
    """A nodal moment: planar, a number, counter-clockwise (ancfgen.model.loads.LoadSet.add_moment); spatial, a
    vector fixed in space (LoadSet.add_spatial_moment)."""

    node: int
    value: float | tuple[float, ...]
    vector: str = "r_x"
    profile: LoadFactor | None = None
    name: str | None = None  # for [initial] static / released


@dataclass(frozen=True)
class Gravity:
    """The acceleration of gravity, on the mesh (closed-form element vectors) and on each body."""

    g: tuple[float, ...]
    profile: LoadFactor | None = None  # with a profile, gravity is a timed load (its work is booked in W_loads)
    name: str | None = None  # for [initial] static / released


Load = Force | Moment | Gravity | Pressure | EdgeLoad | LineLoad | FaceLoad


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
        """The body in the model (angle in radians); its form's values are given (Scene.validate)."""
        theta = math.radians(self.angle)
        if self.shape == "rectangle":
            length, height, thickness, density = self.length, self.height, self.thickness, self.density
            assert length is not None and height is not None and thickness is not None and density is not None
            return RigidBody2D.rectangle(length, height, thickness, density, tuple(self.position), theta)
        assert self.mass is not None and self.inertia is not None
        return RigidBody2D(self.mass, self.inertia, tuple(self.position), theta)


@dataclass(frozen=True)
class Sensor:
    """A nodal vector (``node``, ``vector``), the same vector interpolated at a surface point (``at`` = (u, v)),
    or a rigid body's coordinates (``body``)."""

    name: str
    node: int | None = None
    vector: str = "r"
    body: str | None = None
    at: tuple[float, ...] | None = None
    # or "rotation": the node's rotation from the reference (ancfgen.model.rotation); "section", "strain",
    # "stress": a beam's readouts at the station at[0] (and the section point at[1:]; ancfgen.model.readouts)
    quantity: str = "vector"


SENSOR_QUANTITIES = ("vector", "rotation", *READOUT_QUANTITIES)


@dataclass(frozen=True)
class Initial:
    """Rigid initial motion: velocity + angular_velocity x (r - center); angular_velocity a number in the plane,
    a 3-vector in space; None: no rotation, the origin, no translation. ``static``: the initial displacement is
    the static solution under the named loads (a pre-stressed start), ``released`` of them act in it only."""

    angular_velocity: float | tuple[float, ...] | None = None
    center: tuple[float, ...] | None = None
    velocity: tuple[float, ...] | None = None
    static: tuple[str, ...] | None = None  # start from the static solution under these [[load]] names
    released: tuple[str, ...] | None = None  # of those, the loads that act in the static start only
    mode: int | None = None  # add the velocity field of this natural mode (1: the lowest) of the start state
    mode_speed: float | None = None  # the largest speed of a node's position in it (m/s)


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
    """[output]: the results folder, the plots, and how often a ParaView frame is written."""

    folder: str | None = None
    plot: bool = True
    vtu_every: int | None = None  # records between VTU frames; None: at most ~200 frames; 0: none


# ---- the schema: every key, once ---------------------------------------------------------------------------
_NODE = Key("node", INTEGER, "the node (from 0; negative counts from the end, -1 the last)")
_NODE_OR_AT = Key("node", INTEGER, "the node (as above), or give `at`", None)


def _at(meaning: str) -> Key:
    """The key ``at``: a point [u, v] of a surface (lengths along the mesh's x and y, in [0, a] x [0, b]), or
    [u, v, w] of a solid."""
    return Key("at", VECTOR, "surface elements and solids: instead of `node`, " + meaning, None, "m",
               size="2 (surface) or 3 (solid) components")


_PLACEMENT = (Key("origin", VECTOR, "where the local origin goes", (0.0, 0.0, 0.0), "m", size=3),
              Key("axes", MATRIX, "the local x, y and z axes in global coordinates (orthonormal, right-handed; "
                                  "default: the global axes)", None, size=3))


def _angle(meaning: str, default: Any = REQUIRED) -> Key:
    """The key ``angle`` of a surface: degrees in (0, 360]."""
    return Key("angle", NUMBER, meaning, default, "degrees", low=0, high=360, closed=("high",))


TOP = Table("scene", (Key("name", STRING, "scene name, one path component (no `/`, `\\` or `..`); the default "
                                          "results folder is `results/<name>`"),
                      Key("description", STRING, "free text", "")),
            "the top level of the file (besides its tables)")
GEOMETRY = Choice("geometry", {
    "line": Table("geometry", (
        Key("start", VECTOR, "the first node: [x, y], or [x, y, z] for spatial elements", unit="m",
            size="2 or 3 components"),
        Key("end", VECTOR, "the last node, as many components as start", unit="m", size="as many as start"),
        Key("up", VECTOR, "spatial elements: the direction of r_z (made normal to the line)", (0.0, 0.0, 1.0),
            size=3)),
        "straight beam line", 'kind = "line"', Line),
    "arc": Table("geometry", (
        Key("center", VECTOR, "the centre of the circle: [x, y], or [x, y, z] for spatial elements (two: z = 0)",
            unit="m", size="2, or 3 for spatial elements"),
        Key("radius", NUMBER, "its radius", unit="m", low=0),
        Key("start_angle", NUMBER, "the angle of the first node (from the local x axis towards the local y axis)",
            unit="degrees"),
        Key("end_angle", NUMBER, "the angle of the last node (counter-clockwise about the local z axis when > "
                                 "start_angle; must differ from it)", unit="degrees"),
        Key("axes", MATRIX, "spatial elements: the local x, y and z axes in global coordinates (orthonormal, "
                            "right-handed): the arc lies in the plane of local x and y, r_z along local z (default: "
                            "the global axes, the plane z = 0)", None, size=3)),
        "circular arc in a plane", 'kind = "arc"', Arc),
    "helix": Table("geometry", (
        Key("radius", NUMBER, "the coil radius (to the centre line)", unit="m", low=0),
        Key("pitch", NUMBER, "the rise per turn along the local z axis (nonzero; negative: a left-handed coil)",
            unit="m"),
        Key("turns", NUMBER, "the number of turns (need not be whole)", low=0),
        Key("center", VECTOR, "the point on the axis level with the first node", (0.0, 0.0, 0.0), "m", size=3),
        Key("axes", MATRIX, "the local x, y and z axes in global coordinates (orthonormal, right-handed): the "
                            "coil turns about local z, counter-clockwise, from the local x axis (default: the "
                            "global axes)", None, size=3)),
        "spatial elements: a helix, x the arc length along it; r_y the principal normal (towards the axis) and "
        "r_z the binormal (the Frenet frame); example: scenes/helix_spring.toml", 'kind = "helix"', Helix),
    "rectangle": Table("geometry", (
        Key("a", NUMBER, "the side along x", unit="m", low=0), Key("b", NUMBER, "the side along y", unit="m", low=0),
        *_PLACEMENT), "surface elements: a flat rectangle in the local x-y plane", 'kind = "rectangle"', Rectangle),
    "annulus": Table("geometry", (
        Key("inner", NUMBER, "the inner radius (x runs along the inner rim: u = inner phi)", unit="m", low=0),
        Key("outer", NUMBER, "the outer radius (> inner; y runs along the radius from the inner rim)", unit="m",
            low=0),
        _angle("the sector's angle (360: the full annulus, closed in x unless slit)", 360.0),
        Key("slit", BOOL, "the full annulus cut at phi = 0: the cut's rims are the edges x0 and x1", False),
        *_PLACEMENT), "surface elements: a flat annular sector in the local x-y plane", 'kind = "annulus"', Annulus),
    "cylinder": Table("geometry", (
        Key("radius", NUMBER, "about the local z axis", unit="m", low=0),
        _angle("the patch's angle from the local x axis (x is the arc length: u = radius phi; 360: closed in x)"),
        Key("length", NUMBER, "along the local z axis (y)", unit="m", low=0),
        *_PLACEMENT), "surface elements: a cylindrical patch", 'kind = "cylinder"', Cylinder),
    "sphere": Table("geometry", (
        Key("radius", NUMBER, "about the local origin", unit="m", low=0),
        _angle("the zone's longitude from the local x axis (x along the parallels: u = radius phi; 360: closed "
               "in x)"),
        Key("polar_hole", NUMBER, "the colatitude of the rim about the local z axis where y starts (v = radius "
                                  "(theta - polar_hole))", unit="degrees", low=0, high=180),
        Key("end", NUMBER, "the colatitude where y ends (> polar_hole; 90: a hemisphere)", 90.0, unit="degrees",
            low=0, high=180),
        *_PLACEMENT), "surface elements: a spherical zone", 'kind = "sphere"', Sphere),
    "box": Table("geometry", (
        Key("a", NUMBER, "the side along x", unit="m", low=0), Key("b", NUMBER, "the side along y", unit="m", low=0),
        Key("c", NUMBER, "the side along z", unit="m", low=0), *_PLACEMENT),
        "solids: a box along the local axes", 'kind = "box"', Box),
    "ring_sector": Table("geometry", (
        Key("inner", NUMBER, "the inner radius (x runs along the inner rim: u = inner phi)", unit="m", low=0),
        Key("width", NUMBER, "the radial width (z runs along the radius from the inner rim)", unit="m", low=0),
        Key("height", NUMBER, "along the local z axis (y)", unit="m", low=0),
        Key("angle", NUMBER, "the sector's angle from the local x axis (below 360: a closed ring is not meshed)",
            unit="degrees", low=0, high=360),
        *_PLACEMENT), "solids: a curved bar, an annular sector in the local x-y plane extruded along local z",
        'kind = "ring_sector"', RingSector),
}, "the beam line (x is the arc length along it), the reference surface of plates and shells, with its "
   "parameters u along x from 0 to its side a and v along y from 0 to b (the edges x0: u = 0, x1: u = a, "
   "y0: v = 0, y1: v = b), or the reference volume of solids, with w along z from 0 to c (the faces x0, x1, "
   "y0, y1, z0, z1)")
MESH = Table("mesh", (Key("elements", COUNTS, "equal elements along the line; on a surface [n_x, n_y], along "
                                              "x and y; in a solid [n_x, n_y, n_z]", low=1, closed=("low",)),
                      Key("max_memory", NUMBER, "the memory a model may take: a mesh whose estimate (Scene.memory: "
                                                "the element coordinates and the tangent's storage) is larger is "
                                                "refused before anything is allocated (default: the machine's "
                                                "physical memory)", None, "GB", low=0)),
             "the mesh")
ELEMENT = Table("element", (
    Key("variant", STRING, "the element variant (below, and docs/elements/<variant>.md)",
        choices=tuple(available_variants())),
    Key("options", TABLE, "the variant's options by name, e.g. `{ axial_strain = \"green\" }` (below)", {}),
    Key("quadrature", TABLE, "Gauss points per energy term: an integer, or one per direction (`[nx, ny]`), "
                             "each in 1..20 (default: the variant's)", {}),
    Key("strategy", STRING, "kernel strategy: quadrature, preint (pre-integrated St. Venant-Kirchhoff "
                            "tensors) or closed_form (beam2d_full svk, straight reference); default: the "
                            "measured winner (ancfgen/model/strategy_defaults.json, "
                            "docs/benchmarks/strategies.md)", None, choices=tuple(STRATEGIES)),
    Key("specialize", STRINGS, "kernels compiled for this scene (ancfgen.kernels.specialize, built on demand "
                               "and cached): \"quadrature\" (the rule as constants) and/or \"section\" (every "
                               "parameter but L folded in) or \"all\" (L too); the mesh's elements must share "
                               "the folded values; quadrature strategy only (docs/benchmarks/"
                               "specializations.md)", (), choices=("quadrature", "section", "all"))),
    "the element type")
MATERIAL = Table("material", (
    Key("E", NUMBER, "Young's modulus", unit="Pa", low=0),
    Key("nu", NUMBER, "Poisson's ratio", 0.0, low=-1.0, high=0.5),
    Key("rho", NUMBER, "density (a dynamic or eigen analysis needs rho > 0)", 0.0, "kg/m³", low=0,
        closed=("low",)),
    Key("c01", NUMBER, "Mooney-Rivlin's second constant (law `mooney_rivlin` only: c10 = mu/2 - c01, "
                       "mu = E / (2 (1 + nu)), 0 <= c01 <= mu/2)", 0.0, "Pa", low=0, closed=("low",)),
    Key("sigma_y", NUMBER, "the yield stress of the plastic laws `j2` (radial return, consistent tangent) and "
                           "`j2_thesis` (the thesis's update of the plastic strains after every Newton iteration; "
                           "static only); J2 in the Green strain with St. Venant-Kirchhoff elasticity, over "
                           "plastic cells: `[element] quadrature = { plastic = [n_x, n_y, n_z] }` cells per element",
        0.0, "Pa", low=0, closed=("low",)),
    Key("H_iso", NUMBER, "the linear isotropic hardening modulus of the plastic laws (0: perfectly plastic)", 0.0,
        "Pa", low=0, closed=("low",)),
    Key("law", STRING, "the material law of a continuum variant (its `laws` below; docs/elements/<variant>.md "
                       "shows each): an energy density of the variant's strain measure", None),
), "the material: elastic constants, density and the law (continuum variants)", record=Material)
_SHEAR = Key("shear_factor", NUMBER, "k_s of the shear-deformable variants and of the continuum beams' law "
                                     "`timoshenko` (default: Cowper's for the material's nu)", None, low=0)
_TORSION = Key("torsion_constant", NUMBER, "Saint-Venant's torsion constant J of the spatial continuum beams' law "
                                           "`timoshenko` (default: the rectangle's series, the circle's polar "
                                           "moment)", None, "m⁴", low=0)
SECTION = Choice("section", {
    "rectangle": Table("section", (
        Key("height", NUMBER, "in the plane of bending", unit="m", low=0),
        Key("width", NUMBER, "out of the plane", unit="m", low=0), _SHEAR, _TORSION),
        "rectangular cross-section", 'shape = "rectangle"', lambda **v: Section("rectangle", **v)),
    "circle": Table("section", (Key("diameter", NUMBER, "its diameter", unit="m", low=0), _SHEAR, _TORSION),
                    "circular cross-section (cables, geometrically exact beams, and the spatial continuum beams with "
                    "the disk rule across it; the planar continuum beams need a rectangle)", 'shape = "circle"',
                    lambda **v: Section("circle", **v)),
    "stiffnesses": Table("section", (
        Key("EA", NUMBER, "axial stiffness", None, "N", low=0),
        Key("EI", NUMBER, "bending stiffness", None, "N m²", low=0),
        Key("GA", NUMBER, "shear stiffness k_s G A (the correction included)", None, "N", low=0),
        Key("rhoA", NUMBER, "mass per length (a dynamic or eigen analysis needs it)", None, "kg/m", low=0),
        Key("rhoI", NUMBER, "rotary inertia per length (geometrically exact beams; dynamic or eigen)", None,
            "kg m", low=0)),
        "the section by the stiffnesses and inertias the variant's energy is written in (cables, geometrically "
        "exact beams; [material] is then absent): each key the variant has must be given, any other is an "
        "error", 'shape = "stiffnesses"', lambda **v: Section("stiffnesses", **v)),
}, "the cross-section", by="shape")
# what each key of shape = "stiffnesses" is (the parameter it gives: ancfgen.model.mesh.SECTION_STIFFNESSES)
STIFFNESSES = {"EA": "axial stiffness", "EI": "bending stiffness", "GA": "shear stiffness",
               "rhoA": "mass per length", "rhoI": "rotary inertia"}
CONTINUUM_PARAMS = {"E", "H", "T"}  # a variant with these integrates its continuum over the section
PLATE_SECTION = Table("section", (Key("thickness", NUMBER, "the plate's or shell's thickness", unit="m", low=0),),
                      "surface elements (plates, shells): the thickness alone", "no shape", record=PlateSection)
FIX = Table("fix", (
    _NODE,
    Key("coordinates", STRINGS, "nodal vectors held (\"r\"), or one component of one (\"r_x.y\")", ()),
    Key("kind", STRING, "line meshes: a support preset, its coordinates added to `coordinates` (see below; "
                        "ancfgen.model.mesh.support_coordinates): clamp (a rigid wall: r, the fibres r_y, r_z, and "
                        "r_x's transverse components), pin (r's spatial components) or simple (a roller: r's "
                        "components normal to the line; spatial beams with r_y and r_z also r_y's component along "
                        "r_z, the twist)", None, choices=LINE_SUPPORTS)),
            "coordinates held at their reference values (array of tables): `coordinates`, `kind` or both (their "
            "union)", record=Fix)
SUPPORT = Table("support", (
    Key("edge", STRING, "surface elements: the edge of the surface (x0: u = 0, x1: u = a, y0: v = 0, y1: v = b)",
        None, choices=EDGES),
    Key("kind", STRING, "surface edges -- clamp: every coordinate of the edge's nodes; simple: r and the gradient "
                        "along the edge (an immovable hinge line); simple_hard: simple, and the fibre r_z does not "
                        "tilt along the edge; symmetry: the plane through the edge and the normal is a plane of "
                        "symmetry; free: nothing (ancfgen.model.surface.edge_dofs). Solid faces -- clamp: r of the "
                        "face's nodes and the gradients along the face (the one across it is free); symmetry: the "
                        "face's plane is a plane of symmetry; free (ancfgen.model.volume.face_dofs)",
        choices=tuple(dict.fromkeys(SUPPORTS + FACE_SUPPORTS))),
    Key("face", STRING, "solids: the face of the volume (x0: u = 0, x1: u = a, y0, y1, z0, z1)", None,
        choices=FACES)),
    "an edge of a surface mesh or a face of a volume mesh held at its reference values (array of tables); "
    "simple_hard and symmetry need the edge's tangent (and normal), a face's symmetry its normal, along global "
    "axes", record=Support)
_START = Key("start", NUMBER, "the time the factor leaves 0", 0.0, "s")
_OFF = Key("off", NUMBER, "the switch-off time: f = 0 from then on (after start, or the first time)", None, "s")
LOAD_PROFILES = Choice("profile", {
    "ramp": Table("profile", (Key("end", NUMBER, "the time f reaches 1 (after start)", unit="s"), _START, _OFF),
                  "(t − start)/(end − start) between 0 and 1", 'kind = "ramp"', Ramp),
    "smooth_step": Table("profile", (Key("end", NUMBER, "the time f reaches 1 (after start)", unit="s"),
                                     _START, _OFF),
                         "s²(3 − 2s), s = (t − start)/(end − start) between 0 and 1 (f′ = 0 at both ends)",
                         'kind = "smooth_step"', SmoothStep),
    "step": Table("profile", (_START, _OFF), "0 before start, 1 from start on", 'kind = "step"', Step),
    "sine": Table("profile", (Key("frequency", NUMBER, "", unit="Hz", low=0),
                              Key("phase", NUMBER, "", 0.0, "degrees"),
                              Key("start", NUMBER, "the time the sine starts (0 before)", 0.0, "s"), _OFF),
                  "sin(2π frequency (t − start) + phase) from start on", 'kind = "sine"', Sine),
    "table": Table("profile", (Key("times", VECTOR, "t_i, increasing", unit="s"),
                               Key("values", VECTOR, "f_i, as many as times"), _OFF),
                   "piecewise linear through (t_i, f_i); f_0 before t_0, the last value after the last time",
                   'kind = "table"', TableFactor),
}, "the time factor f(t) of a load in a dynamic analysis (ancfgen.model.profiles): the load is F f(t); every "
   "profile takes `off`, a switch-off time", noun="load profile")
_PROFILE = Key("profile", TABLE, "its time factor f(t) in a dynamic analysis (default: 1; Load profiles below)",
               None, choice=LOAD_PROFILES)
_LOAD_NAME = Key("name", STRING, "its name, unique (for [initial] static and released)", None)
LOAD = Choice("load", {
    "force": Table("load", (_NODE_OR_AT, Key("value", VECTOR, "[Fx, Fy] (or [Fx, Fy, Fz])", unit="N", size=DIM),
                            Key("vector", STRING, "the nodal vector it acts on (on a gradient: a generalized "
                                                  "force)", "r"),
                            _at("the node nearest to the surface point [u, v] (lengths along the mesh's x "
                                "and y; SurfaceMesh.node_at), or to the solid's point [u, v, w]"), _PROFILE, _LOAD_NAME),
                   "a nodal force", 'kind = "force"', Force),
    "moment": Table("load", (_NODE, Key("value", NUMBER_OR_VECTOR, "planar: a number, counter-clockwise; "
                                                              "spatial: [Mx, My, Mz], fixed in space", unit="N m",
                                        size="1 (planar) or 3 (spatial) components"),
                             Key("vector", STRING, "planar: the gradient whose angle it turns (see below)", "r_x"),
                             _PROFILE, _LOAD_NAME),
                    "a nodal moment", 'kind = "moment"', Moment),
    "gravity": Table("load", (Key("g", VECTOR, "the acceleration of gravity", unit="m/s²", size=DIM), _PROFILE, _LOAD_NAME),
                     "closed-form element gravity vectors, and m g on each rigid body's x and y",
                     'kind = "gravity"', Gravity),
    "line": Table("load", (
        Key("value", VECTOR, "[qx, qy] (or [qx, qy, qz]) per length of the reference line", unit="N/m", size=DIM),
        Key("elements", NODES, "the elements it acts on (from 0; negative counts from the end)", None),
        _PROFILE, _LOAD_NAME),
        "line meshes: a dead distributed load along the beam's centre line", 'kind = "line"', LineLoad),
    "pressure": Table("load", (
        Key("value", NUMBER, "the pressure, positive along the reference normal r_x × r_y (or along `direction`)",
            unit="Pa"),
        Key("direction", VECTOR, "a fixed direction of the pressure instead of the reference normal", None,
            size=3), _PROFILE, _LOAD_NAME),
        "surface elements: a dead pressure over the reference surface", 'kind = "pressure"', Pressure),
    "edge": Table("load", (
        Key("edge", STRING, "the edge it acts along (as for [[support]])", choices=EDGES),
        Key("value", VECTOR, "[Fx, Fy, Fz] per length of the reference edge", unit="N/m", size=3), _PROFILE, _LOAD_NAME),
        "surface elements: a dead line load along an edge", 'kind = "edge"', EdgeLoad),
    "face": Table("load", (
        Key("face", STRING, "the face it acts on (as for [[support]])", choices=FACES),
        Key("traction", VECTOR, "[tx, ty, tz] per reference area, fixed in direction", None, "Pa", size=3),
        Key("pressure", NUMBER, "per reference area, against the face's reference outward normal (> 0 pushes "
                                "in)", 0.0, "Pa"), _PROFILE, _LOAD_NAME),
        "solids: a dead traction and/or pressure on a face", 'kind = "face"', FaceLoad),
}, "loads (array of tables)")
_POSITION = Key("position", VECTOR, "the centre of mass at t = 0", unit="m", size=2)
_ANGLE = Key("angle", NUMBER, "the orientation of the body x axis at t = 0, counter-clockwise", 0.0, "degrees")
_SIZES = ("length", "height", "thickness", "density")
BODY_FORMS = (
    Table("body", (Key("name", STRING, "unique; joints and sensors use it"),
                   Key("length", NUMBER, "along the body x axis", unit="m", low=0),
                   Key("height", NUMBER, "across it", unit="m", low=0),
                   Key("thickness", NUMBER, "out of the plane", unit="m", low=0),
                   Key("density", NUMBER, "", unit="kg/m³", low=0), _POSITION, _ANGLE),
          "a uniform rectangular plate (mass and polar inertia from RigidBody2D.rectangle)", 'shape = "rectangle"'),
    Table("body", (Key("name", STRING, "unique; joints and sensors use it"),
                   Key("mass", NUMBER, "", unit="kg", low=0),
                   Key("inertia", NUMBER, "polar, about the centre of mass", unit="kg m²", low=0), _POSITION, _ANGLE),
          "explicit mass and inertia", "no shape"),
)
SENSOR_FORMS = (
    Table("sensor", (Key("name", STRING, "its name (unique)"), _NODE_OR_AT,
                     Key("vector", STRING, "the nodal vector reported", "r"),
                     Key("at", VECTOR, "instead of `node`: on a surface or a solid, the point [u, v] or [u, v, "
                                       "w] (lengths along the mesh's x, y, z) where the vector is interpolated "
                                       "with the shape functions (a gradient: the derivative along x or y "
                                       "there); on a beam, the station [s] of a section sensor, [s, y] or [s, "
                                       "y, z] of a strain or stress sensor (s along the reference centre line "
                                       "from node 0, y and z across the section from it, along its height and "
                                       "width)", None, "m", size="1 to 3 components (see the text)"),
                     Key("quantity", STRING, "vector: the nodal vector's value and displacement; rotation: the "
                                             "node's rotation from the reference, read off its gradients (planar: "
                                             "the angle, rad; spatial: the rotation vector); section: the section "
                                             "forces and moments at the node or station (N, N m); strain, stress: "
                                             "the Green strain or the Cauchy stress (Pa) at the point (see below)",
                         "vector",
                         choices=SENSOR_QUANTITIES)),
          "the value and displacement of a nodal vector, a beam node's rotation (and their rates in a dynamic "
          "analysis), or a beam's section forces, strain or stress", "node = ... or at = ..."),
    Table("sensor", (Key("name", STRING, "its name (unique)"), Key("body", STRING, "the body's name")),
          "a rigid body's (x, y, theta)", "body = ..."),
)
INITIAL = Table("initial", (
    Key("angular_velocity", NUMBER_OR_VECTOR, "ω: a number (counter-clockwise) in a planar scene, a 3-vector "
                                              "[ω_x, ω_y, ω_z] in a spatial one (default: no rotation)", None,
        "rad/s", size="1 (planar) or 3 (spatial) components"),
    Key("center", VECTOR, "the centre of the rotation (default: the origin)", None, "m", size=DIM),
    Key("velocity", VECTOR, "the translation (default: none)", None, "m/s", size=DIM),
    Key("static", STRINGS, "start displaced: from the static solution under the [[load]]s of these names (at "
                           "full value, profiles aside; [[fix]] held, no joints or bodies)", None),
    Key("released", STRINGS, "of the `static` loads, those that act in the static start only, not in the run "
                             "(a pluck: released at t = 0)", None),
    Key("mode", INTEGER, "add the velocity field of this natural mode (1: the lowest) of the start state, held "
                         "by [[fix]] and the joints (as `kind = \"eigen\"` finds it), scaled by mode_speed", None,
        low=1, closed=("low",)),
    Key("mode_speed", NUMBER, "the largest speed of a node's position in the modal velocity field (its sign: "
                              "the mode's largest entry moves forward)", None, "m/s")),
    "the initial state of a dynamic analysis: a rigid motion of the mesh and every body, v = velocity + ω × "
    "(x − center) (examples: scenes/free_flight.toml, planar; scenes/spin_3d.toml, spatial), a pre-stressed "
    "start (scenes/pluck.toml), and a natural mode's velocity field (scenes/modal_start.toml)",
    record=Initial)
_STATIC_NOTES = {
    "initial_step": Key("", "", "the first load-factor increment"),
    "min_step": Key("", "", "the smallest increment before the solver stops"),
    "max_step": Key("", "", "the largest increment"),
    "growth": Key("", "", "increment growth factor after an easy step"),
    "easy_iterations": Key("", "", "a step that converged in at most this many iterations lets the next grow"),
    "max_iterations": Key("", "", "Newton iterations per step before it is cut"),
    "rtol_residual": Key("", "", "|R| <= rtol_residual max(|λ F_ext|, |Q_int|) + atol_residual + round-off"),
    "atol_residual": Key("", "", "see rtol_residual", unit="N"),
    "rtol_increment": Key("", "", "|δ_i| <= rtol_increment size_i (the beam length for positions, 1 for "
                                  "slopes)"),
    "singular_pivot": Key("", "", "smallest / largest LU pivot below which the tangent counts as singular"),
}
_DYNAMIC_NOTES = {
    "t_end": Key("", "", "the end time", unit="s", low=0),
    "h": Key("", "", "the time step (<= t_end)", unit="s", low=0),
    "rho_inf": Key("", "", "spectral radius at infinite frequency (1: no numerical dissipation)", low=0, high=1,
                   closed=("low", "high")),
    "scheme": Key("", "", "generalized-α, Newmark's average acceleration, HHT-α (α from rho_inf), or the "
                          "energy-momentum midpoint rule with discrete gradients (conserves energy and momenta; no "
                          "rho_inf, no error control; ancfgen.solvers.energy_momentum)",
                  choices=("generalized_alpha", "newmark", "hht", "energy_momentum")),
    "newton": Key("", "", "full: a fresh tangent every iteration; modified: kept while Newton contracts",
                  choices=("full", "modified")),
    "max_iterations": Key("", "", "Newton iterations per step before it is cut", low=1, closed=("low",)),
    "tol_increment": Key("", "", "|dq_i| <= tol_increment size_i (the beam length for positions, 1 for slopes)",
                         low=0),
    "tol_constraint": Key("", "", "|g_r| <= tol_constraint size_r (the size of the residual row)", low=0),
    "modified_contraction": Key("", "", "modified Newton refactors when |dq_k| > this |dq_(k-1)|", low=0, high=1,
                                closed=("high",)),
    "h_min": Key("", "", "the smallest step before the run stops (<= h; default h / 1024)", unit="s", low=0),
    "compiled": Key("", "", "the Newton loop of a step in C (ancfgen.solvers._stepper); false: the Python "
                            "reference"),
    "rayleigh_mass": Key("", "", "α of the Rayleigh damping D = α M + β K_0", unit="1/s", low=0, closed=("low",)),
    "rayleigh_stiffness": Key("", "", "β (K_0: the tangent stiffness at the initial configuration)", unit="s",
                              low=0, closed=("low",)),
    "growth": Key("", "", "step growth factor after easy steps", low=1, closed=("low",)),
    "easy_iterations": Key("", "", "a step that converged in at most this many iterations lets the next grow",
                           low=0, closed=("low",)),
    "energy_tolerance": Key("", "", "the energy monitor: the run stops (status failed) when the energy balance "
                                    "H = E_kin + E_strain + V_gravity − W_loads − W_joints − W_damping grows by more "
                                    "than this fraction of the largest energy in play so far, E_kin + E_strain + "
                                    "|V_gravity| + |W_loads| + |W_joints| + |W_damping| "
                                    "(ancfgen.solvers.dynamics.EnergyMonitor). H <= S, so 1 never stops a run (it "
                                    "only measures, as the Python API's None)", low=0, high=1, closed=("high",)),
    "error_tolerance": Key("", "", "error-controlled steps: the error of the coordinates at t_end, as a fraction "
                                   "of their sizes (the length scale for positions, 1 for slopes), held by error "
                                   "per unit step -- each step's local error (Zienkiewicz-Xie estimate) at most "
                                   "error_tolerance size_i h / t_end; h is the first step (default: fixed steps)",
                           low=0, high=1),
    "h_max": Key("", "", "error-controlled steps: the largest step (default t_end / 10)", unit="s", low=0),
    "output_every": Key("", "", "steps between the rows of timeseries.csv", low=1, closed=("low",)),
}
STATIC_KEYS = keys_of(StaticSettings, _STATIC_NOTES)
EIGEN_KEYS = (Key("modes", INTEGER, "the number of modes", 6, low=1, closed=("low",)),
              Key("about", STRING, "linearize about the reference, or about the static equilibrium under the "
                                   "scene's loads (solved first with the static keys)", "reference",
                  choices=("reference", "static")))
SOLVER = Choice("solver", {
    "static": Table("solver", STATIC_KEYS, "load-stepped Newton to equilibrium under the loads "
                                           "(ancfgen.solvers.static.StaticSettings)", 'kind = "static"'),
    "dynamic": Table("solver", keys_of(DynamicAnalysis, _DYNAMIC_NOTES),
                     "generalized-α for the index-3 equations of motion from the reference configuration "
                     "(ancfgen.solvers.dynamics.DynamicSettings, read by type)", 'kind = "dynamic"'),
    "eigen": Table("solver", EIGEN_KEYS + STATIC_KEYS,
                   "the lowest natural frequencies and mode shapes (ancfgen.solvers.eigen.natural_modes); joints "
                   "are eliminated through a null-space basis of their Jacobian", 'kind = "eigen"'),
}, "the analysis", default="static")
OUTPUT = Table("output", (
    Key("folder", STRING, "the results folder: a relative path inside the working directory (`ancfgen run --out` "
                          "writes anywhere)", None),
    Key("plot", BOOL, "write the PNG plots", True),
    Key("vtu_every", INTEGER, "dynamic only: rows between ParaView frames (0: none; default: at most about 200 "
                              "frames)", None, low=0, closed=("low",))),
    "the results folder", record=Output)


def joint_choice() -> Choice:
    """[[joint]]: the forms of every kind of ancfgen.scene.joints (a kind may have several)."""
    return Choice("joint", {k: cls.forms[0] for k, cls in kinds().items()}, "constraints solved with "
                  "multipliers (dynamic and eigen analyses only; array of tables)")


# ---- the scene -----------------------------------------------------------------------------------------------
# Scene.memory: bytes per entry of the element tangents, per element coordinate and per global coordinate.
# The peak of Model.from_scene and one tangent, measured with ru_maxrss (benchmarks/mesh_memory.py): 82-86 B per
# tangent entry for cable2d and beam3243 lines of 5e3-4e5 elements, 70 for plate_navier (1e4, 4e4 elements),
# the coordinate terms included; the solver's factorization comes on top (the estimate is a lower bound).
TANGENT_BYTES, COORDINATE_BYTES, DOF_BYTES = 80, 64, 64

@dataclass(frozen=True)
class Scene:
    """What to solve: geometry, mesh, element, material, section, boundary conditions, loads, bodies, joints,
    sensors, the analysis and its output; read from TOML (``from_toml``) or built in Python (``validate``)."""

    name: str
    geometry: Geometry
    elements: int | tuple[int, ...]  # along a line; (n_x, n_y) on a surface; (n_x, n_y, n_z) in a solid
    element: ElementChoice
    material: Material | None  # None: a section of stiffnesses (shape = "stiffnesses")
    section: Section | PlateSection | None  # None: a solid's (its geometry is the whole body)
    fixes: tuple[Fix, ...] = ()
    supports: tuple[Support, ...] = ()
    bodies: tuple[Body, ...] = ()
    loads: tuple[Load, ...] = ()
    sensors: tuple[Sensor, ...] = ()
    joints: tuple[Joint, ...] = ()
    initial: Initial | None = None
    solver: Analysis = field(default_factory=StaticSettings)
    output: Output = field(default_factory=Output)
    description: str = ""
    source: str = "<python>"
    max_memory: float | None = None  # [mesh] max_memory, GB; None: the machine's physical memory

    @property
    def surface(self) -> bool:
        """Whether the geometry is a surface (plates and shells; Scene.validate pairs it with the element)."""
        return isinstance(self.geometry, SURFACES)

    @property
    def solid(self) -> bool:
        """Whether the geometry is a volume (solids; Scene.validate pairs it with the element)."""
        return isinstance(self.geometry, SOLIDS)

    @property
    def n_nodes(self) -> int:
        """Nodes of the line mesh: elements (nodes per element - 1) + 1; of a surface mesh (n_x + 1) (n_y + 1),
        or n_x (n_y + 1) when it is closed in x (ancfgen.model.surface); of a volume mesh the lattice's
        (p n_x + 1) (p n_y + 1) (p n_z + 1), p = 2 for nodes at mid-edges (ancfgen.model.volume)."""
        if self.solid:
            try:
                info = variant_info(self.element.variant)
                p = lattice_step(info)
            except KeyError:  # an unknown variant is reported by validate()
                p = 1
            assert isinstance(self.elements, tuple)  # a solid's (Scene.validate)
            return math.prod([p * n + 1 for n in self.elements])
        if self.surface:
            n_x, n_y = self.elements  # type: ignore[misc]  # a surface's (Scene.validate)
            return (n_x + (0 if self.geometry.surface().closed_u else 1)) * (n_y + 1)  # type: ignore[union-attr]
        try:
            per = variant_info(self.element.variant).n_nodes - 1
        except KeyError:  # an unknown variant is reported by validate()
            per = 1
        assert isinstance(self.elements, int)  # a line's (Scene.validate)
        return self.elements * per + 1

    @property
    def kind(self) -> str:
        """The analysis: "static", "dynamic" or "eigen"."""
        if isinstance(self.solver, DynamicAnalysis):
            return "dynamic"
        return "eigen" if isinstance(self.solver, EigenAnalysis) else "static"

    def node_index(self, node: int) -> int:
        """The node's index from 0 (a negative one counts from the end)."""
        return node % self.n_nodes

    def body_index(self, name: str) -> int:
        """The position of the body called ``name`` in ``bodies`` (and in Assembly.bodies)."""
        return [b.name for b in self.bodies].index(name)

    @classmethod
    def from_toml(cls, path: str | Path) -> Scene:
        """Read and check a scene file; SceneError naming the file and the key."""
        path = Path(path)
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise SceneError(f"{path}: no such scene file") from None
        except IsADirectoryError:
            raise SceneError(f"{path}: is a folder, not a scene file") from None
        except UnicodeDecodeError as err:
            raise SceneError(f"{path}: not a text (TOML) file: byte {err.start} is not UTF-8") from None
        except OSError as err:
            raise SceneError(f"{path}: cannot read the scene file: {err.strerror or err}") from None
        except tomllib.TOMLDecodeError as err:
            raise SceneError(f"{path}: not valid TOML: {err}") from None
        return cls.from_dict(data, source=str(path))

    @classmethod
    def from_dict(cls, data: dict, source: str = "<dict>") -> Scene:
        """Read and check the tables of a scene (``source`` names it in errors)."""
        scene = _read(Reader(source), data)
        scene.validate()
        return scene

    def validate(self) -> None:
        """Check the values that need the whole scene (node ranges, vector names, option values); a Scene
        built in Python gets the range checks of its records here too."""
        fail = Reader(self.source).fail
        self._validate_finite(fail)
        self._validate_folders(fail)
        if self.element.variant not in available_variants():
            fail("element.variant", f"unknown variant {self.element.variant!r}; known: {available_variants()}")
        info = variant_info(self.element.variant)
        self._validate_shape(fail, info)
        self._validate_size(fail, info)
        checks = Checks(fail, info, self.n_nodes, tuple(b.name for b in self.bodies))
        self._validate_element(checks)
        if self.material is not None:
            _check_record(fail, MATERIAL, self.material, "material")
        for i, fx in enumerate(self.fixes):
            checks.node(f"fix[{i}].node", fx.node)
            if not fx.coordinates and fx.kind is None:
                fail(f"fix[{i}]", "give coordinates (e.g. [\"r\", \"r_x.y\"]), a kind (\"clamp\", \"pin\" or "
                     "\"simple\") or both")
            if fx.kind is not None and fx.kind not in LINE_SUPPORTS:
                fail(f"fix[{i}].kind", f"must be one of {alternatives(LINE_SUPPORTS)}, got {fx.kind!r}")
            if fx.kind is not None and (self.surface or self.solid):
                fail(f"fix[{i}].kind", f"{info.name} is a {'solid' if self.solid else 'surface element'}: a "
                     "support kind holds a node of a beam line; hold the " +
                     ("faces of a solid with [[support]] (face, kind)" if self.solid else
                      "edges of a surface with [[support]] (edge, kind)") + ", or give coordinates")
            for c in fx.coordinates:
                name, _, comp = c.partition(".")
                checks.vector(f"fix[{i}].coordinates", name)
                if comp and comp not in info.components:
                    fail(f"fix[{i}].coordinates", f"{c!r}: component must be one of {list(info.components)}")
        for i, ld in enumerate(self.loads):
            self._validate_load(checks, ld, f"load[{i}]")
        self._validate_bodies(checks)
        self._validate_sensors(checks)
        self._validate_analysis(checks)

    def _validate_finite(self, fail: Callable[[str, str], NoReturn]) -> None:
        """Every number of every record finite (a Python scene's too; the reader refuses NaN and infinity as it
        reads)."""
        parts: list[tuple[str, Any]] = [
            ("geometry", self.geometry), ("material", self.material), ("section", self.section),
            ("initial", self.initial), ("solver", self.solver), ("output", self.output),
            ("mesh.max_memory", self.max_memory)]
        for table, items in (("load", self.loads), ("body", self.bodies), ("sensor", self.sensors),
                             ("joint", self.joints)):
            parts += [(f"{table}[{i}]", item) for i, item in enumerate(items)]
        for where, value in parts:
            _check_finite(fail, where, value)

    def _validate_folders(self, fail: Callable[[str, str], NoReturn]) -> None:
        """The name is one path component (its results go to results/<name>); the [output] folder a relative
        path that stays inside the working directory (a folder elsewhere is given as ``ancfgen run --out``)."""
        name = self.name
        if not isinstance(name, str) or not name.strip() or any(c in name for c in "/\\\0") or ".." in name:
            fail("name", f"must be a plain name (the results go to results/<name>): no '/', '\\' or '..', "
                 f"got {name!r}")
        folder = self.output.folder
        if folder is not None:
            parts = PurePosixPath(folder.replace("\\", "/"))
            if not folder.strip() or parts.is_absolute() or PureWindowsPath(folder).drive or ".." in parts.parts:
                fail("output.folder", f"must be a relative path inside the working directory (not absolute, no "
                     f"'..'), got {folder!r}; give a folder elsewhere with `ancfgen run --out FOLDER`")

    @property
    def n_elements(self) -> int:
        """The elements of the mesh: the count along a line, n_x n_y on a surface, n_x n_y n_z in a solid."""
        return math.prod(self.elements) if isinstance(self.elements, tuple | list) else self.elements

    def memory(self) -> float:
        """The bytes the model needs at least (an estimate made before anything is allocated): per element
        ``n_c**2 TANGENT_BYTES + n_c COORDINATE_BYTES`` for its n_c coordinates (the tangent's storage and the
        assembly's set-up of its pattern dominate), per global coordinate ``DOF_BYTES``."""
        info = variant_info(self.element.variant)
        n_c = info.n_dof
        return float(self.n_elements * (n_c**2 * TANGENT_BYTES + n_c * COORDINATE_BYTES)
                     + self.n_nodes * (n_c // info.n_nodes) * DOF_BYTES)

    def _validate_size(self, fail: Callable[[str, str], NoReturn], info: VariantInfo) -> None:
        """The model's memory estimate (``memory``) within [mesh] max_memory, or the machine's memory."""
        limit, what = (self.max_memory * 1e9, "[mesh] max_memory") if self.max_memory is not None else (
            physical_memory(), "the machine's physical memory")
        if limit is None:
            return
        need = self.memory()
        if need > limit:
            fail("mesh.elements", f"{self.n_elements} {info.name} elements need about {need / 1e9:.3g} GB, more "
                 f"than the {limit / 1e9:.3g} GB of {what}: use fewer elements (or set [mesh] max_memory, in GB, "
                 "if the memory is there)")

    def _validate_shape(self, fail: Callable[[str, str], NoReturn], info: VariantInfo) -> None:
        """The geometry, mesh, section and supports against the element: a beam's line or arc, one count and a
        beam section; a surface element's surface, [n_x, n_y] and a thickness."""
        g, surface = self.geometry, is_surface(info)
        shape = "solid" if is_solid(info) else "surface" if surface else "line"
        what = {"solid": "a solid", "surface": "a surface element (plate, shell)", "line": "a beam"}[shape]
        if shape != _shape_of(g):
            kinds = [k for k, form in GEOMETRY.forms.items() if _shape_of(form.record) == shape
                     and (form.record is not Helix or info.dim == 3)]  # a helix is spatial
            fail("geometry.kind", f"{info.name} is {what}: the geometry must be {alternatives(kinds)}, got "
                 f"{_geometry_kind(g)!r}")
        n = tuple(self.elements) if isinstance(self.elements, list) else self.elements  # a Python scene's list too
        directions = {"surface": ("x and y", "[n_x, n_y]"), "solid": ("x, y and z", "[n_x, n_y, n_z]")}.get(shape)
        if directions and not (isinstance(n, tuple) and len(n) == len(directions[1].split(","))):
            fail("mesh.elements", f"{info.name} is {what}: give the elements along {directions[0]}, "
                 f"{directions[1]}, got {n!r}")
        if not directions and not isinstance(n, int):
            fail("mesh.elements", f"{info.name} is {what}: give the number of elements along the line, got "
                 f"{list(n)}")
        for count in n if isinstance(n, tuple) else (n,):
            if isinstance(count, bool) or not isinstance(count, int):
                fail("mesh.elements", f"must be an integer, or integers [n_x, n_y] for a surface ([n_x, n_y, n_z] "
                     f"for a solid), got {n!r}")
            _check_record(fail, MESH, {"elements": count, "max_memory": self.max_memory}, "mesh")
        section = self.section
        if shape == "solid":
            self._validate_solid(fail, info)
            return
        if section is None:
            fail("section", "missing table")
        if surface and not isinstance(section, PlateSection):
            fail("section.shape", f"{info.name} is {what}: its section is its thickness alone ([section] "
                 f"thickness = ..., no shape), not a {section.shape}")
        if not surface and isinstance(section, PlateSection):
            fail("section.thickness", f"{info.name} is {what}: a thickness is the section of surface elements "
                 f"(plates, shells); give shape = 'rectangle' (height, width) or 'circle' (diameter)")
        if isinstance(section, PlateSection):
            _check_record(fail, PLATE_SECTION, section, "section")
            if self.material is None:
                fail("material", "missing table")
        else:
            if section.shape not in SECTION.forms:
                fail("section.shape", f"must be one of {alternatives(SECTION.forms)}, got {section.shape!r}")
            _check_record(fail, SECTION.forms[section.shape], section, "section")
            self._validate_section_keys(fail, info, section)
            if "H" in info.params and section.shape != "rectangle" and \
                    section_rule(info.params, info.dim, section) != "circle":  # continuum beams: height, thickness
                fail("section.shape", f"{info.name} needs a rectangular section (a circle: spatial continuum "
                     "beams only)")
        if not surface:
            assert isinstance(g, Line | Arc | Helix)
            if self.supports:
                fail("support", f"edge supports hold the edges of surface elements; {info.name} is a beam: hold "
                     "its coordinates with [[fix]]")
            if not isinstance(g, Line):
                _check_record(fail, GEOMETRY.forms[_geometry_kind(g)], g, "geometry")
                _check_axes(fail, g.axes)
            if isinstance(g, Helix | Arc) and g.axes is not None and info.dim != 3:
                fail("geometry.axes", f"{info.name} is planar: its geometry lies in the x-y plane (no axes)")
            if isinstance(g, Helix) and info.dim != 3:
                fail("geometry.kind", f"{info.name} is planar: a helix needs a spatial element")
            if isinstance(g, Helix) and g.pitch == 0:
                fail("geometry.pitch", "must be nonzero (a flat coil is an arc), got 0.0")
            if isinstance(g, Arc) and len(g.center) not in {2, info.dim}:
                fail("geometry.center", f"{info.name} is {info.dim}D: the centre needs "
                     f"{'2 or 3' if info.dim == 3 else 2} coordinates, got {len(g.center)}")
            if g.length <= 0:
                fail("geometry", "the beam line has zero length")
            if isinstance(g, Line) and len(g.start) != info.dim:
                fail("geometry.start", f"{info.name} is {info.dim}D: start and end need {info.dim} coordinates, "
                     f"got {len(g.start)}")
            return
        assert isinstance(g, Rectangle | Annulus | Cylinder | Sphere)  # a surface (self.surface)
        _check_record(fail, GEOMETRY.forms[_geometry_kind(g)], g, "geometry")
        if isinstance(g, Annulus) and g.outer <= g.inner:
            fail("geometry.outer", f"must be > inner = {g.inner}, got {g.outer}")
        if isinstance(g, Annulus) and g.slit and g.angle != 360:
            fail("geometry.slit", f"a slit cuts the full annulus (angle = 360); a sector of {g.angle} degrees "
                 "already has two radial edges")
        if isinstance(g, Sphere) and g.end <= g.polar_hole:
            fail("geometry.end", f"must be > polar_hole = {g.polar_hole}, got {g.end}")
        _check_axes(fail, g.axes)
        try:
            closed = g.surface().closed_u
        except ValueError as err:
            fail("geometry", str(err))
        assert isinstance(n, tuple)
        if closed and n[0] < 3:
            fail("mesh.elements", f"a surface closed in x (the full {_geometry_kind(g)}) needs n_x >= 3, got {n[0]}")
        if self.element.specialize:
            fail("element.specialize", "specialized kernels fold the parameters of a line mesh; not for surface "
                 "elements")
        for i, sp in enumerate(self.supports):
            _check_record(fail, SUPPORT, sp, f"support[{i}]")
            if sp.face is not None:
                fail(f"support[{i}].face", f"faces are a solid's; {info.name} is a surface element: give edge")
            if sp.edge is None:
                fail(f"support[{i}].edge", "missing value: the edge of the surface it holds")
            if sp.kind not in SUPPORTS:
                fail(f"support[{i}].kind", f"an edge's support is one of {alternatives(SUPPORTS)}, got {sp.kind!r}")
            self._check_edge(fail, f"support[{i}].edge", sp.edge)

    def _validate_solid(self, fail: Callable[[str, str], NoReturn], info: VariantInfo) -> None:
        """A solid's scene: no [section] (the geometry is the body), a [material], its box or ring sector, no
        specialized kernels, and its supports on faces."""
        g = self.geometry
        assert isinstance(g, Box | RingSector)  # a solid's (Scene._validate_shape)
        if self.section is not None:
            fail("section", f"{info.name} is a solid: its geometry is the whole body (no cross-section); remove "
                 "[section]")
        if self.material is None:
            fail("material", "missing table")
        _check_record(fail, GEOMETRY.forms[_geometry_kind(g)], g, "geometry")
        _check_axes(fail, g.axes)
        try:
            g.volume()
        except ValueError as err:
            fail("geometry", str(err))
        if self.element.specialize:
            fail("element.specialize", "specialized kernels fold the parameters of a line mesh; not for solids")
        for i, sp in enumerate(self.supports):
            _check_record(fail, SUPPORT, sp, f"support[{i}]")
            if sp.edge is not None:
                fail(f"support[{i}].edge", f"edges are a surface's; {info.name} is a solid: give face")
            if sp.face is None:
                fail(f"support[{i}].face", "missing value: the face of the solid it holds")
            if sp.kind not in FACE_SUPPORTS:
                fail(f"support[{i}].kind", f"a face's support is one of {alternatives(FACE_SUPPORTS)}, got "
                     f"{sp.kind!r}")

    def _check_edge(self, fail: Callable[[str, str], NoReturn], key: str, edge: str) -> None:
        """An edge the surface has (a surface closed in x has no x0 and x1)."""
        if edge in ("x0", "x1") and self.geometry.surface().closed_u:  # type: ignore[union-attr]
            fail(key, f"the {_geometry_kind(self.geometry)} is closed in x (angle = 360 degrees): it has no edge "
                 f"{edge!r}; its edges are 'y0' and 'y1'")

    def _check_at(self, fail: Callable[[str, str], NoReturn], key: str, at: tuple[float, ...] | None,
                  info: VariantInfo) -> None:
        """A surface point [u, v] in [0, a] x [0, b] (a surface element's scene only)."""
        if at is None:
            return
        if self.solid:
            if len(at) != 3:
                fail(key, f"expected 3 components [u, v, w] (a point of the solid), got {len(at)}")
            sides = self.geometry.volume().sides  # type: ignore[union-attr]  # a solid's
            if not all(0 <= x <= side * (1 + 1e-12) for x, side in zip(at, sides)):
                fail(key, f"the point {list(at)} is outside the solid: u, v, w in [0, {sides[0]:.6g}] x "
                     f"[0, {sides[1]:.6g}] x [0, {sides[2]:.6g}] (the {_geometry_kind(self.geometry)}'s sides)")
            return
        if not self.surface:
            fail(key, f"at = [u, v] names a point of a surface; {info.name} is a beam: give node")
        if len(at) != 2:
            fail(key, f"expected 2 components [u, v], got {len(at)}")
        geometry = self.geometry.surface()  # type: ignore[union-attr]
        a, b = geometry.a, geometry.b
        if not (0 <= at[0] <= a * (1 + 1e-12) and 0 <= at[1] <= b * (1 + 1e-12)):
            fail(key, f"the point {list(at)} is outside the surface: u in [0, {a:.6g}], v in [0, {b:.6g}] (the "
                 f"{_geometry_kind(self.geometry)}'s sides along x and y)")

    def _validate_element(self, checks: Checks) -> None:
        info, ch = checks.info, self.element
        try:
            chosen = info.complete_options(ch.options)
        except OptionError as why:
            checks.fail(f"element.options.{why.key}", why.reason)
        try:
            law = info.complete_law(self.material.law if self.material is not None else None, chosen)
        except OptionError as why:
            checks.fail("material.law", why.reason)
        problem = material_problem(law, info.law_params, self.material) if self.material is not None else None
        if problem:
            checks.fail(f"material.{problem[0]}", problem[1])
        flavor = info.flavor(chosen, law)
        if (isinstance(self.solver, DynamicAnalysis) and self.solver.scheme == "energy_momentum" and flavor is not None
                and not flavor.discrete_gradient):  # (an on-demand flavor is checked when its kernels are built)
            checks.fail("solver.scheme", f"energy_momentum needs the discrete gradient of the element's energy; "
                        f"{info.name} ({flavor.id}) has none: {flavor.discrete_gradient_refused}")
        # a flavor (options and law) that is not prebuilt is compiled on demand (ancfgen.kernels.cache) when the element is
        # made; its terms are among those of the prebuilt flavors (a term whose density vanishes is dropped)
        terms = ({t.name: len(info.directions) for t in flavor.terms} if flavor is not None else info.term_names(law))
        for key, value in ch.quadrature.items():
            if key not in terms:
                checks.fail(f"element.quadrature.{key}", f"unknown term; terms of {info.name}: {list(terms)}")
            vals = [value] * terms[key] if isinstance(value, int) else value
            if not (isinstance(vals, list) and len(vals) == terms[key]
                    and all(isinstance(v, int) and not isinstance(v, bool) and 1 <= v <= 20 for v in vals)):
                checks.fail(f"element.quadrature.{key}", f"expected {terms[key]} integer(s) in 1..20, got {value!r}")

    def _validate_bodies(self, checks: Checks) -> None:
        """The [[body]] tables (a Python scene's too: missing sizes, sizes of the other form)."""
        fail, names = checks.fail, []
        for i, b in enumerate(self.bodies):
            key = f"body[{i}]"
            if not b.name:
                fail(f"{key}.name", "must not be empty")
            if b.name in names:
                fail(f"{key}.name", f"duplicate body name {b.name!r}")
            names.append(b.name)
            if checks.info.dim != 2:
                fail(key, f"rigid bodies are planar (x, y, theta); {checks.info.name} is not")
            checks.size(f"{key}.position", b.position, 2)
            for name in ("angle", *_SIZES, "mass", "inertia"):
                value = getattr(b, name)
                if value is not None and not (isinstance(value, int | float) and math.isfinite(value)):
                    fail(f"{key}.{name}", f"must be a finite number, got {value!r}")
            if b.shape not in ("rectangle", None):
                fail(f"{key}.shape", f"must be 'rectangle' (or no shape, with mass and inertia), got {b.shape!r}")
            form, other = BODY_FORMS if b.shape == "rectangle" else BODY_FORMS[::-1]
            for k in form.keys:
                if k.required and getattr(b, k.name) is None:
                    fail(f"{key}.{k.name}", "missing value (a rectangle needs length, height, thickness and "
                         "density)" if b.shape else "missing value: give shape = 'rectangle' (length, height, "
                         "thickness, density) or mass and inertia")
            _check_record(fail, form, b, key)
            for name in sorted(other.names - form.names, key=list(Body.__dataclass_fields__).index):
                if getattr(b, name) is not None:
                    fail(f"{key}.{name}", "a rectangle's mass properties follow from its dimensions and density; "
                         "give either shape = 'rectangle' or mass and inertia" if b.shape else
                         "only a shape = 'rectangle' body has dimensions")
        if self.bodies and self.kind != "dynamic":
            fail("body", f"rigid bodies need a dynamic analysis, this one is {self.kind!r} (a static scene holds "
                 "coordinates with [[fix]] only, which cannot hold a body; the eigen analysis takes the ANCF mesh "
                 "only)")

    def _validate_sensors(self, checks: Checks) -> None:
        names = set()
        for i, sn in enumerate(self.sensors):
            key = f"sensor[{i}]"
            given = [k for k in ("node", "at", "body") if getattr(sn, k) is not None]
            if len(given) != 1:
                checks.fail(key, f"give either node (with vector), at (with vector) or body, not "
                            f"{' and '.join(given)}" if given else "missing value: give node (with vector), at (on "
                            "a surface) or body")
            if sn.body is not None:
                checks.body(f"{key}.body", sn.body)
                if sn.vector != "r":
                    checks.fail(f"{key}.vector", "a body sensor reports the body's (x, y, theta); no vector")
            elif sn.quantity not in READOUT_QUANTITIES:  # a readout's `at` is a station (_check_readout)
                if sn.at is not None:
                    self._check_at(checks.fail, f"{key}.at", sn.at, checks.info)
                else:
                    checks.node(f"{key}.node", sn.node)
                checks.vector(f"{key}.vector", sn.vector)
            if sn.quantity not in SENSOR_QUANTITIES:
                checks.fail(f"{key}.quantity", f"must be one of {alternatives(SENSOR_QUANTITIES)}, got "
                            f"{sn.quantity!r}")
            if sn.quantity == "rotation":
                if sn.node is None or self.surface or self.solid:
                    checks.fail(f"{key}.quantity", "a rotation sensor reads a beam node's gradients: give node = "
                                "... on a line mesh (a body sensor has theta already)")
                if sn.vector != "r":
                    checks.fail(f"{key}.vector", "a rotation sensor reads the node's frame, not one vector: "
                                "remove vector")
                try:
                    rotation_kind(checks.info)
                except ValueError as why:
                    checks.fail(f"{key}.quantity", str(why))
            if sn.quantity in READOUT_QUANTITIES:
                self._check_readout(checks, key, sn)
            if sn.name in names:
                checks.fail(f"{key}.name", f"duplicate sensor name {sn.name!r}")
            names.add(sn.name)

    def _check_readout(self, checks: Checks, key: str, sn: Sensor) -> None:
        """A section, strain or stress sensor: a beam, at = [s] (section) or [s, y(, z)] inside the beam line
        and its section, a variant with a recovery (ancfgen.model.recovery) and, for a cable's stress, E."""
        fail, info, q = checks.fail, checks.info, sn.quantity
        if self.surface or self.solid:
            fail(f"{key}.quantity", f"a {q} sensor reads a beam's sections; on a surface or a solid the strains "
                 f"are in the .vtu")
        if sn.vector != "r":
            fail(f"{key}.vector", f"a {q} sensor reads the section, not one vector: remove vector")
        if q == "section" and sn.node is not None:  # at a node: from the internal forces, any line variant
            checks.node(f"{key}.node", sn.node)
            if info.n_nodes == 3 and self.node_index(sn.node) % 2:
                fail(f"{key}.node", f"node {sn.node} is an element's mid node; section forces are read at "
                     f"element ends (even nodes of {info.name})")
            return
        if sn.at is None:
            fail(f"{key}.at", f"a {q} sensor is placed by at = [s{'' if q == 'section' else ', y, ...'}] (s along "
                 f"the beam line from node 0){', or by node' if q == 'section' else ', not by node'}")
        try:
            kind = recovery_kind(info)
        except NotImplementedError:
            fail(f"{key}.quantity", f"{info.name} gives no {q} at a station: its strains are not recovered (the "
                 f"continuum beams' and the cables' are){'; give node = ...' if q == 'section' else ''}")
        cable = kind == LINE
        if q != "section" and cable and info.dim == 3:
            fail(f"{key}.quantity", f"cable3d gives no {q} at a fibre: its curvature is the change of |r_xx| "
                 f"alone (no direction across the section); use quantity = \"section\" (N, M)")
        n_at = 1 if q == "section" else (2 if cable else info.dim)
        if len(sn.at) != n_at:
            fail(f"{key}.at", f"expected {n_at} component(s) {['[s]', '[s, y]', '[s, y, z]'][n_at - 1]}, got "
                 f"{len(sn.at)}")
        length = self.geometry.length  # type: ignore[union-attr]  # a line's
        if not 0 <= sn.at[0] <= length * (1 + 1e-12):
            fail(f"{key}.at", f"the station s = {sn.at[0]:g} is outside the beam line: s in [0, {length:.6g}]")
        if q == "section":
            return
        section = self.section
        assert isinstance(section, Section)  # a line's (Scene.validate)
        if section.shape == "stiffnesses":
            fail(f"{key}.at", f"a {q} sensor needs the section's shape (a rectangle or a circle), not its "
                 f"stiffnesses")
        y = sn.at[1:]
        if section.shape == "circle":
            inside = math.hypot(*y) <= section.diameter / 2 * (1 + 1e-12)
            extent = f"within the circle of diameter {section.diameter:g}"
        else:
            half = (section.height / 2, section.width / 2)
            inside = all(abs(c) <= h * (1 + 1e-12) for c, h in zip(y, half))
            extent = f"|y| <= {half[0]:g}" + ("" if len(y) == 1 else f", |z| <= {half[1]:g}")
        if not inside:
            fail(f"{key}.at", f"the section point {list(y)} is outside the section: {extent}")

    def _validate_analysis(self, checks: Checks) -> None:
        fail, kind, s = checks.fail, self.kind, self.solver
        if isinstance(s, DynamicAnalysis):
            _check_record(fail, SOLVER.forms["dynamic"], s, "solver")
            if s.h > s.t_end:
                fail("solver.h", f"must be <= t_end = {s.t_end}, got {s.h}")
            if s.h_min is not None and s.h_min > s.h:
                fail("solver.h_min", f"must be <= h = {s.h}, got {s.h_min}")
            if s.h_max is not None and s.error_tolerance is None:
                fail("solver.h_max", "bounds the steps of error control; give error_tolerance too (fixed steps "
                     "take h)")
            if s.h_max is not None and s.h_max < s.h:
                fail("solver.h_max", f"must be >= h = {s.h} (the first step), got {s.h_max}")
            if s.scheme == "energy_momentum" and s.error_tolerance is not None:
                fail("solver.error_tolerance", "the energy-momentum scheme has no error estimate yet: fixed steps "
                     "only (or the generalized-α scheme with error control)")
            try:
                s.parameters()
            except ValueError as why:
                fail("solver", str(why).removeprefix("dynamics: "))
        if isinstance(s, EigenAnalysis):
            _check_record(fail, Table("solver", EIGEN_KEYS), s, "solver")
        if kind != "static" and self.material is not None and self.material.rho <= 0:
            fail("material.rho", f"a {kind} analysis needs a mass: rho must be > 0, got {self.material.rho}")
        if self.joints and kind == "static":
            fail("joint", "joints are for dynamic and eigen analyses; hold coordinates of a static scene with "
                 "[[fix]]")
        if self.joints and isinstance(s, EigenAnalysis) and s.about == "static":
            fail("joint", "the static solve of about = 'static' handles [[fix]] only, not joints")
        if self.initial is not None and kind != "dynamic":
            fail("initial", f"an initial state (a rigid motion, a pre-stressed start) needs a dynamic analysis, "
                 f"this one is {kind!r}")
        if self.output.vtu_every is not None and kind != "dynamic":
            fail("output.vtu_every", "only a dynamic analysis writes VTU frames")
        _check_record(fail, OUTPUT, self.output, "output")
        for i, jt in enumerate(self.joints):
            jt.check(checks, f"joint[{i}]")
        self._validate_load_names(fail)
        if self.initial is not None:
            for name in ("center", "velocity"):
                checks.size(f"initial.{name}", getattr(self.initial, name), checks.info.dim)
            w, info = self.initial.angular_velocity, checks.info
            given = w if w is None or isinstance(w, int | float) else list(w)
            size = len(given) if isinstance(given, list) else None
            if info.dim == 2 and size is not None:
                fail("initial.angular_velocity", f"{info.name} is planar: ω is one number (rad/s, "
                     f"counter-clockwise), got {given}")
            if info.dim == 3 and given is not None and size != 3:
                fail("initial.angular_velocity", f"{info.name} is spatial: ω is a vector [ω_x, ω_y, ω_z] (rad/s), "
                     f"got {given}")


    def _validate_section_keys(self, fail: Callable[[str, str], NoReturn], info: VariantInfo,
                               section: Section) -> None:
        """Every section key the variant reads, none it does not: a section of stiffnesses gives exactly the
        variant's EA, EI, GAs, rhoA, rhoI (the masses for a dynamic or eigen analysis), without [material];
        shear_factor only for a flavor with a shear correction (GAs or ks: the law timoshenko's for the continuum
        beams), torsion_constant only for a spatial flavor that reads it (the law timoshenko's kt12, kt13)."""
        try:
            law = info.complete_law(self.material.law if self.material is not None else None)
        except OptionError:  # _validate_element names it
            law = None
        params = set(info.law_reads(law))
        if section.shear_factor is not None and not params & {"GAs", "ks"}:
            readers = [other for other, names in info.law_params.items() if "ks" in names]
            fail("section.shear_factor", f"{info.name} has no shear correction to take (its parameters: "
                 f"{sorted(params)}): remove shear_factor" + (
                     f"; with law {law} its shear is the continuum's over the plane section (k_s = 1): the law "
                     f"{readers[0]} takes k_s" if readers else ""))
        if section.torsion_constant is not None and ("kt12" not in params or info.dim != 3):
            readers = [other for other, names in info.law_params.items() if "kt12" in names]
            fail("section.torsion_constant", f"{info.name} with law {law} has no Saint-Venant torsion to take: "
                 "remove torsion_constant" + (f" or use law {readers[0]}" if readers and info.dim == 3 else
                                              (" (a planar element does not twist)" if readers else "")))
        if section.shape != "stiffnesses":
            if self.material is None:
                fail("material", "missing table (only a section of shape = 'stiffnesses' needs none)")
            return
        if params & CONTINUUM_PARAMS:
            fail("section.shape", f"{info.name} integrates its continuum over the section (parameters "
                 f"{list(info.params)}): give shape = 'rectangle' (height, width) and [material]; stiffnesses are "
                 "for variants whose energy is written in them")
        if self.material is not None:
            fail("material", "the section gives the stiffnesses (shape = 'stiffnesses'); this [material] would "
                 "not be read: remove it")
        if section.shear_factor is not None:
            fail("section.shear_factor", "GA is the shear stiffness with the correction included; remove "
                 "shear_factor")
        for key, what in STIFFNESSES.items():
            value, needed = getattr(section, key), SECTION_STIFFNESSES[key] in params
            if value is not None and not needed:
                fail(f"section.{key}", f"{info.name} has no {what} (its parameters: {list(info.params)}): remove it")
            mass = key in ("rhoA", "rhoI")
            if value is None and needed and (not mass or self.kind != "static"):
                fail(f"section.{key}", f"missing value: {info.name} needs its {what}" +
                     (f" in a {self.kind} analysis" if mass else ""))
            if value is not None and not value > 0:
                fail(f"section.{key}", f"must be > 0, got {value}")

    def _validate_load_names(self, fail: Callable[[str, str], NoReturn]) -> None:
        """Load names unique; [initial] static names loads, released some of those; the static start holds
        [[fix]] only (the static solver takes no joints or bodies) and takes no rigid rotation."""
        names: list[str] = []
        for i, ld in enumerate(self.loads):
            if ld.name is not None and ld.name in names:
                fail(f"load[{i}].name", f"duplicate load name {ld.name!r}")
            if ld.name is not None:
                names.append(ld.name)
        ini = self.initial
        if ini is None:
            return
        for name in ini.static or ():
            if name not in names:
                fail("initial.static", f"no [[load]] is named {name!r}; " +
                     (f"the named ones: {names}" if names else "give the load a name = ..."))
        for name in ini.released or ():
            if name not in (ini.static or ()):
                fail("initial.released", f"{name!r} is not among initial.static = {list(ini.static or ())}: only "
                     "a load of the static start can be released")
        if ini.static and self.joints:
            fail("initial.static", "the static start holds [[fix]] coordinates only, not joints")
        if ini.static and self.bodies:
            fail("initial.static", "the static start is of the mesh alone; a scene with [[body]] cannot have one")
        if ini.static and ini.angular_velocity:
            fail("initial.angular_velocity", "a rigid rotation of a pre-stressed start is not supported (its "
                 "velocity field is of the reference positions); give velocity only")
        if (ini.mode is None) != (ini.mode_speed is None):
            fail("initial.mode" if ini.mode is None else "initial.mode_speed",
                 "a modal start needs both mode (which) and mode_speed (how fast)")

    def _validate_load(self, checks: Checks, ld: Load, key: str) -> None:
        info, fail = checks.info, checks.fail
        if ld.profile is not None and self.kind != "dynamic":
            fail(f"{key}.profile", f"a time factor needs a dynamic analysis; this one is {self.kind!r} (a static "
                 "analysis scales every load by its load factor)")
        if isinstance(ld, Gravity):
            checks.size(f"{key}.g", ld.g, info.dim)
            return
        if isinstance(ld, FaceLoad):
            if not self.solid:
                fail(f"{key}.kind", f"a face load acts on a solid's face; {info.name} is not a solid")
            _check_record(fail, LOAD.forms["face"], ld, key)
            checks.size(f"{key}.traction", ld.traction, 3)
            if ld.traction is None and ld.pressure == 0:
                fail(key, "give a traction [tx, ty, tz] and/or a pressure")
            return
        if isinstance(ld, LineLoad):
            if self.solid:
                fail(f"{key}.kind", f"a line load acts along a beam line; on the solid {info.name} use kind = "
                     "\"face\" (a traction or pressure on a face)")
            if self.surface:
                fail(f"{key}.kind", f"a line load acts along a beam line; on the surface element {info.name} use "
                     "kind = \"edge\" (along an edge) or \"pressure\"")
            checks.size(f"{key}.value", ld.value, info.dim)
            for k in ld.elements or ():
                if not -self.n_elements <= k < self.n_elements:
                    fail(f"{key}.elements", f"element {k} is out of range: the mesh has {self.n_elements} elements "
                         f"(0 to {self.n_elements - 1}, or negative from the end)")
            return
        if isinstance(ld, Pressure | EdgeLoad):
            if self.solid:
                fail(f"{key}.kind", f"{info.name} is a solid: a pressure or traction acts on one of its faces, "
                     "kind = \"face\" (face, traction, pressure)")
            if not self.surface:
                fail(f"{key}.kind", f"a {'pressure' if isinstance(ld, Pressure) else 'line load on an edge'} acts "
                     f"on surface elements (plates, shells), not on {info.name}")
            if isinstance(ld, Pressure):
                checks.size(f"{key}.direction", ld.direction, 3)
                if ld.direction is not None and not any(ld.direction):
                    fail(f"{key}.direction", "must not be zero")
            else:
                _check_record(fail, LOAD.forms["edge"], ld, key)
                self._check_edge(fail, f"{key}.edge", ld.edge)
                checks.size(f"{key}.value", ld.value, info.dim)
            return
        if isinstance(ld, Force) and ld.at is not None and ld.node is not None:
            fail(key, "give either node or at, not both")
        if isinstance(ld, Force) and ld.at is None and ld.node is None:
            fail(f"{key}.node", "missing value (or give at = [u, v] on a surface)")
        if isinstance(ld, Force) and ld.at is not None:
            self._check_at(fail, f"{key}.at", ld.at, info)
        else:
            checks.node(f"{key}.node", ld.node)
        _validate_nodal_load(checks, ld, key)


def _validate_nodal_load(checks: Checks, ld: Force | Moment, key: str) -> None:
    info, fail = checks.info, checks.fail
    vectors = info.vector_names
    if isinstance(ld, Moment) and "theta" in info.components:  # the node's angle is a coordinate
        if ld.vector not in ("r_x", vectors[0]):  # r_x: the default
            fail(f"{key}.vector", f"a moment on {info.name} acts on the rotation angle theta of {vectors[0]!r}; "
                 f"give vector = {vectors[0]!r} or none")
        return
    if isinstance(ld, Moment) and info.dim == 3:
        if not isinstance(ld.value, tuple) or len(ld.value) != 3:
            fail(f"{key}.value", f"{info.name} is spatial: a moment is a vector [Mx, My, Mz] (N m), got {ld.value}")
        if ld.vector != "r_x":
            fail(f"{key}.vector", "a spatial moment turns the node's frame of gradients, not one vector: remove "
                 "vector")
        try:
            rotation_kind(info)
        except ValueError as why:
            fail(f"{key}.kind", str(why))
        return
    checks.vector(f"{key}.vector", ld.vector)
    if isinstance(ld, Force):
        checks.size(f"{key}.value", ld.value, info.dim)
    if isinstance(ld, Moment) and isinstance(ld.value, tuple):
        fail(f"{key}.value", f"{info.name} is planar: a moment is one number (N m, counter-clockwise), got "
             f"{list(ld.value)}")
    if isinstance(ld, Moment) and ld.vector == "r":
        fail(f"{key}.vector", "a moment acts through a gradient vector (r_x or r_y), not r")


def _check_finite(fail: Callable[[str, str], NoReturn], where: str, value: Any, whole: Any = None) -> None:
    """Every float in ``value`` (a number, a list or tuple of them, a record or a dict of them, nested) is finite;
    the key named is the record's field."""
    whole = value if whole is None else whole
    if isinstance(value, float) and not math.isfinite(value):
        fail(where, f"must be finite, got {whole!r}")
    elif isinstance(value, tuple | list):
        for v in value:
            _check_finite(fail, where, v, whole)
    elif isinstance(value, dict):
        for k, v in value.items():
            _check_finite(fail, f"{where}.{k}", v)
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        for f in dataclasses.fields(value):
            _check_finite(fail, f"{where}.{f.name}", getattr(value, f.name))


def physical_memory() -> float | None:
    """The machine's physical memory in bytes (POSIX sysconf), None where it is not known."""
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, OSError, ValueError):
        return None


def _check_record(fail, table: Table, record: Any, where: str) -> None:
    """The range and choice of every key of ``table`` in ``record`` (a record with those fields, or a dict)."""
    values = record if isinstance(record, dict) else vars(record)
    for key in table.keys:
        value = values[key.name]
        why = key.violation(value) if value is not None and key.type != STRINGS else None
        if why:
            fail(f"{where}.{key.name}", why)


def _check_axes(fail: Callable[[str, str], NoReturn], axes: Axes) -> None:
    """[geometry] axes (given) three orthonormal, right-handed axes."""
    if axes is not None:
        R = np.array(axes).T
        if not np.allclose(R.T @ R, np.eye(3), atol=1e-12) or np.linalg.det(R) < 0:
            fail("geometry.axes", f"must be three orthonormal axes, right-handed (x × y = z), got "
                 f"{[list(a) for a in axes]}")


def _shape_of(g: Any) -> str:
    """"solid", "surface" or "line": what a geometry record (or its class) is the reference of."""
    cls = g if isinstance(g, type) else type(g)
    return "solid" if cls in SOLIDS else "surface" if cls in SURFACES else "line"


def _geometry_kind(g: Geometry) -> str:
    """The ``kind`` of [geometry] that reads into a record like ``g``."""
    return next(k for k, form in GEOMETRY.forms.items() if form.record is type(g))


# ---- the reader ---------------------------------------------------------------------------------------------
def _read(r: Reader, d: dict) -> Scene:
    """A Scene from the TOML tables (every key checked as SCHEMA declares it)."""
    tables = ("geometry", "mesh", "element", "material", "section", "fix", "support", "body", "load", "sensor",
              "joint", "initial", "solver", "output")
    r.only(d, "scene", TOP.names | set(tables))
    top = r.read(TOP, {k: v for k, v in d.items() if k not in tables}, "scene")
    return Scene(
        name=top["name"], description=top["description"],
        geometry=_geometry(r, r.table(d, "geometry")),
        **_mesh(r, r.table(d, "mesh")),
        element=_element(r, r.table(d, "element")),
        material=r.build(MATERIAL, r.table(d, "material"), "material") if "material" in d else None,
        section=_section(r, r.table(d, "section")) if "section" in d else None,
        fixes=tuple(r.build(FIX, t, f"fix[{i}]") for i, t in enumerate(r.array(d, "fix"))),
        supports=tuple(r.build(SUPPORT, t, f"support[{i}]") for i, t in enumerate(r.array(d, "support"))),
        bodies=tuple(_body(r, t, f"body[{i}]") for i, t in enumerate(r.array(d, "body"))),
        loads=tuple(r.record(LOAD, t, f"load[{i}]") for i, t in enumerate(r.array(d, "load"))),
        sensors=tuple(_sensor(r, t, f"sensor[{i}]") for i, t in enumerate(r.array(d, "sensor"))),
        joints=tuple(_joint(r, t, f"joint[{i}]") for i, t in enumerate(r.array(d, "joint"))),
        initial=r.build(INITIAL, r.table(d, "initial"), "initial") if "initial" in d else None,
        solver=_solver(r, r.table(d, "solver", required=False)),
        output=r.build(OUTPUT, r.table(d, "output", required=False), "output"),
        source=r.source,
    )


def _mesh(r: Reader, m: dict) -> dict[str, Any]:
    """The Scene fields of [mesh]: ``elements`` and ``max_memory``."""
    values = r.read(MESH, m, "mesh")
    return {"elements": values["elements"], "max_memory": values["max_memory"]}


def _geometry(r: Reader, g: dict) -> Geometry:
    kind, form = r.form(GEOMETRY, g, "geometry")
    if kind == "line":
        start = r.value(g, form.key("start"), "geometry.start")
        if len(start) not in (2, 3):
            r.fail("geometry.start", f"expected 2 or 3 components, got {len(start)}")
        end = r.value(g, form.key("end"), "geometry.end")
        if len(end) != len(start):
            r.fail("geometry.end", f"expected {len(start)} components, got {len(end)}")
    geometry = r.record(GEOMETRY, g, "geometry")
    if isinstance(geometry, Arc) and geometry.start_angle == geometry.end_angle:
        r.fail("geometry.end_angle", "must differ from start_angle")
    return geometry


def _section(r: Reader, t: dict) -> Section | PlateSection:
    """A beam's cross-section (by its ``shape``) or, without a shape, a plate's thickness."""
    if "shape" not in t and "thickness" in t:
        return r.build(PLATE_SECTION, t, "section")
    if "shape" not in t:
        r.fail("section.shape", f"missing value: give shape ({alternatives(SECTION.forms)}) for a beam, or "
               "thickness for a surface element")
    return r.record(SECTION, t, "section")


def _element(r: Reader, e: dict) -> ElementChoice:
    r.only(e, "element", ELEMENT.names)
    variant = r.value(e, Key("variant", STRING, ""), "element.variant")
    if variant not in available_variants():
        r.fail("element.variant", f"unknown variant {variant!r}; known: {available_variants()}")
    values = r.read(ELEMENT, {k: v for k, v in e.items() if k != "specialize"}, "element")
    for k, v in values["options"].items():
        if not isinstance(v, str):
            r.fail(f"element.options.{k}", f"must be a string, got {v!r}")
    specialize, strategy = e.get("specialize", []), values["strategy"]
    if not (isinstance(specialize, list) and all(isinstance(w, str) for w in specialize)
            and set(specialize) <= set(ELEMENT.key("specialize").choices)
            and len(set(specialize)) == len(specialize) and not {"section", "all"} <= set(specialize)):
        r.fail("element.specialize", f"expected a list of 'quadrature' and one of 'section' or 'all', got "
               f"{specialize!r}")
    if specialize and strategy not in (None, "quadrature"):
        r.fail("element.specialize", f"specialized kernels use the quadrature strategy, not {strategy!r}")
    return ElementChoice(variant, values["options"], values["quadrature"], strategy, tuple(specialize))


def _body(r: Reader, t: dict, key: str) -> Body:
    if "shape" in t:
        shape = r.value(t, Key("shape", STRING, ""), f"{key}.shape")
        if shape != "rectangle":
            r.fail(f"{key}.shape", f"must be 'rectangle' (or no shape, with mass and inertia), got {shape!r}")
        return Body(shape="rectangle", **r.read(BODY_FORMS[0], t, key, {"shape"}))
    return Body(**r.read(BODY_FORMS[1], t, key))


def _sensor(r: Reader, t: dict, key: str) -> Sensor:
    if not {"node", "at", "body"} & set(t):
        r.fail(f"{key}.node", "missing value (or give at: a point of a surface or a solid, a beam's station for "
               "quantity = \"section\", \"strain\" or \"stress\"; or body)")
    return Sensor(**r.read(SENSOR_FORMS[1] if "body" in t else SENSOR_FORMS[0], t, key))


def _joint(r: Reader, t: dict, key: str) -> Joint:
    kind, _ = r.form(joint_choice(), t, key)
    return kinds()[kind].read(r, t, key)


def _solver(r: Reader, s: dict) -> Analysis:
    kind, form = r.form(SOLVER, s, "solver")
    values = r.read(form, s, "solver", {"kind"})
    if kind == "dynamic":
        return DynamicAnalysis(**values)
    eigen = {k.name: values.pop(k.name) for k in EIGEN_KEYS} if kind == "eigen" else None
    settings = StaticSettings(**values)
    try:
        settings.validate()
    except ValueError as err:
        r.fail("solver", str(err).removeprefix("solver: "))
    return settings if eigen is None else EigenAnalysis(static=settings, **eigen)


SCHEMA: tuple[Table | Choice | tuple[Table, ...], ...] = (
    TOP, GEOMETRY, MESH, ELEMENT, MATERIAL, SECTION, PLATE_SECTION, FIX, SUPPORT, LOAD, BODY_FORMS, SENSOR_FORMS,
    INITIAL, SOLVER, OUTPUT)
"""Every table of a scene file, in the order of docs/scenes.md (the joints: joint_choice())."""

