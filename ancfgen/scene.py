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
    [material]  E = ..., nu = 0.0, rho = 0.0
    [section]   shape = "rectangle", height = h, width = w    |  shape = "circle", diameter = d
    [[fix]]     node = 0, coordinates = ["r", "r_x.y"]         # a whole vector, or one component (.x/.y)
    [[load]]    kind = "force",   node = -1, value = [Fx, Fy], vector = "r"
                kind = "moment",  node = -1, value = M, vector = "r_x"
                kind = "gravity", g = [gx, gy]
    [[sensor]]  name = "tip", node = -1, vector = "r"          # reports value and displacement
    [solver]    kind = "static", initial_step, min_step, max_step, growth, max_iterations,
                rtol_residual, atol_residual, rtol_increment
    [output]    folder = "results/<name>", plot = true

Node indices count from 0; negative ones count from the end (-1 = last node). Every value is checked,
and an error names the file and the key.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field, fields
from pathlib import Path

from .element import available_variants, variant_metadata
from .mesh import Material, Section
from .static import StaticSettings


class SceneError(ValueError):
    """A scene value is missing, unknown or impossible; the message names the file and the key."""


@dataclass(frozen=True)
class Line:
    start: tuple[float, float]
    end: tuple[float, float]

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
class Sensor:
    name: str
    node: int
    vector: str = "r"


@dataclass(frozen=True)
class Output:
    folder: str | None = None
    plot: bool = True


@dataclass(frozen=True)
class Scene:
    name: str
    geometry: Line | Arc
    elements: int
    element: ElementChoice
    material: Material
    section: Section
    fixes: tuple[Fix, ...] = ()
    loads: tuple[Force | Moment | Gravity, ...] = ()
    sensors: tuple[Sensor, ...] = ()
    solver: StaticSettings = field(default_factory=StaticSettings)
    output: Output = field(default_factory=Output)
    description: str = ""
    source: str = "<python>"

    @property
    def n_nodes(self) -> int:
        return self.elements + 1

    def node_index(self, node: int) -> int:
        return node % self.n_nodes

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
        meta = variant_metadata(self.element.variant)
        vectors = [v for v, _ in meta["node_vectors"]]
        comps = "xyz"[: meta["dim"]]
        for key, value in self.element.options.items():
            if key not in meta["options"]:
                err(f"element.options.{key}", f"unknown option for {self.element.variant}; "
                    f"known: {sorted(meta['options'])}")
            if value not in meta["options"][key]:
                err(f"element.options.{key}", f"{value!r} is not one of {meta['options'][key]}")
        terms = {t["name"]: len(meta["directions"]) for t in meta["flavors"][0]["terms"]}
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
        if self.element.variant == "beam2d_full" and self.section.shape != "rectangle":
            err("section.shape", "beam2d_full needs a rectangular section")

        def node(key: str, n: int) -> None:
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
                if comp and (len(comp) != 1 or comp not in comps):
                    err(f"fix[{i}].coordinates", f"{c!r}: component must be one of {list(comps)}")
        for i, ld in enumerate(self.loads):
            if isinstance(ld, Gravity):
                if len(ld.g) != meta["dim"]:
                    err(f"load[{i}].g", f"expected {meta['dim']} components")
                continue
            node(f"load[{i}].node", ld.node)
            vector(f"load[{i}].vector", ld.vector)
            if isinstance(ld, Force) and len(ld.value) != meta["dim"]:
                err(f"load[{i}].value", f"expected {meta['dim']} components, got {len(ld.value)}")
            if isinstance(ld, Moment) and ld.vector == "r":
                err(f"load[{i}].vector", "a moment acts through a gradient vector (r_x or r_y), not r")
        names = set()
        for i, sn in enumerate(self.sensors):
            node(f"sensor[{i}].node", sn.node)
            vector(f"sensor[{i}].vector", sn.vector)
            if sn.name in names:
                err(f"sensor[{i}].name", f"duplicate sensor name {sn.name!r}")
            names.add(sn.name)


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
                               "fix", "load", "sensor", "solver", "output"})
        return Scene(
            name=self.string(d, "name"),
            description=self.string(d, "description", ""),
            geometry=self.geometry(self.table(d, "geometry")),
            elements=self._mesh(self.table(d, "mesh")),
            element=self.element(self.table(d, "element")),
            material=self.material(self.table(d, "material")),
            section=self.section(self.table(d, "section")),
            fixes=tuple(self.fix(t, f"fix[{i}]") for i, t in enumerate(self.array(d, "fix"))),
            loads=tuple(self.load(t, f"load[{i}]") for i, t in enumerate(self.array(d, "load"))),
            sensors=tuple(self.sensor(t, f"sensor[{i}]") for i, t in enumerate(self.array(d, "sensor"))),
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
            self.only(g, "geometry", {"kind", "start", "end"})
            return Line(self.vector(g, "geometry.start", 2), self.vector(g, "geometry.end", 2))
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
        self.only(e, "element", {"variant", "options", "quadrature"})
        variant = self.string(e, "element.variant")
        if variant not in available_variants():
            self.fail("element.variant", f"unknown variant {variant!r}; known: {available_variants()}")
        options = self.table(e, "element.options", required=False)
        for k, v in options.items():
            if not isinstance(v, str):
                self.fail(f"element.options.{k}", f"must be a string, got {v!r}")
        quadrature = self.table(e, "element.quadrature", required=False)
        return ElementChoice(variant, dict(options), dict(quadrature))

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
        shape = self.string(s, "section.shape")
        if shape == "rectangle":
            self.only(s, "section", {"shape", "height", "width"})
            return Section("rectangle", height=self.number(s, "section.height", positive=True),
                           width=self.number(s, "section.width", positive=True))
        if shape == "circle":
            self.only(s, "section", {"shape", "diameter"})
            return Section("circle", diameter=self.number(s, "section.diameter", positive=True))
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

    def sensor(self, t: dict, key: str) -> Sensor:
        self.only(t, key, {"name", "node", "vector"})
        return Sensor(self.string(t, f"{key}.name"), self.integer(t, f"{key}.node"),
                      self.string(t, f"{key}.vector", "r"))

    def solver(self, s: dict) -> StaticSettings:
        names = {f.name for f in fields(StaticSettings)}
        self.only(s, "solver", names | {"kind"})
        kind = s.get("kind", "static")
        if kind != "static":
            self.fail("solver.kind", f"only 'static' analyses exist so far, got {kind!r}")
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

    def output(self, o: dict) -> Output:
        self.only(o, "output", {"folder", "plot"})
        plot = o.get("plot", True)
        if not isinstance(plot, bool):
            self.fail("output.plot", f"must be true or false, got {plot!r}")
        folder = o.get("folder")
        if folder is not None and not isinstance(folder, str):
            self.fail("output.folder", f"must be a string, got {folder!r}")
        return Output(folder, plot)
