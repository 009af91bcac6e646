"""Mode labels (ancfgen.post.modes) against modes whose kind beam and plate theory tell, computed here.

Steel-like E = 2e11 Pa, rho = 7800 kg/m^3, nu = 0 (G = E/2) unless said, L = 1 m. A mode is identified by
its frequency: the computed mode nearest the analytic frequency of a kind must be within a few per cent of it
and carry that kind's label. References:

- Euler-Bernoulli cantilever / free-free: omega = (beta L)^2 sqrt(EI / (rho A L^4)), beta L the roots of
  cos(bL) cosh(bL) = -1 / +1 (Blevins, Formulas for Natural Frequency and Mode Shape, table 8-1);
- axial (clamped-free rod): f = sqrt(E / rho) / (4 L); torsion of a circular shaft (J = I_p):
  f = sqrt(G J / (rho I_p)) / (4 L) (Blevins, table 8-19);
- Timoshenko cantilever (Phil. Mag. 41 (1921) 744) with Cowper's k_s = 10 (1 + nu) / (12 + 11 nu) for the
  rectangle (J. Appl. Mech. 33 (1966) 335) and rotary inertia, by its transfer matrix;
- Kirchhoff's simply supported plate: f_mn = pi/2 ((m/a)^2 + (n/b)^2) sqrt(D / (rho h)), D = E h^3 / 12
  (1 - nu^2) (Leissa, Vibration of Plates, NASA SP-160, eq. 4.5);
- a plate layer whose mid-surface is held: thickness stretch f = sqrt(12 E / rho) / (2 pi h) and transverse
  shear f = sqrt(12 G / rho) / (2 pi h) for nu = 0 (a uniform director mode: stiffness E h or G h per area,
  rotary inertia rho h^3 / 12).
"""

from __future__ import annotations

import dataclasses
import json
from functools import cache

import numpy as np
import pytest
import scipy.linalg as sla
from scipy.optimize import brentq

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.post.modes import SLOPE_ONLY, classify_modes
from ancfgen.scene import Scene
from ancfgen.scene.build import Model
from ancfgen.solvers.eigen import natural_modes
from ancfgen.study import models
from ancfgen.study.run import run_scene

E, RHO, L = 2.0e11, 7800.0, 1.0
G = E / 2  # nu = 0
H, W = 0.04, 0.02  # rectangle: height along r_y, width along r_z
STRONG, WEAK = W * H**3 / 12, H * W**3 / 12  # its second moments about r_z and r_y
D_CIRCLE = 0.04


def beta(sign: float, count: int) -> np.ndarray:
    """The lowest positive roots of cos(b) cosh(b) = sign (-1: clamped-free, +1: free-free, b = 0 skipped)."""
    f = lambda b: np.cos(b) * np.cosh(b) - sign
    first = 0 if sign < 0 else 1
    return np.array([brentq(f, j * np.pi, (j + 1) * np.pi, xtol=1e-14) for j in range(first, first + count)])


def euler_bernoulli(b: np.ndarray, inertia: float, area: float) -> np.ndarray:
    """Hz."""
    return b**2 * np.sqrt(E * inertia / (RHO * area * L**4)) / (2 * np.pi)


AXIAL = np.sqrt(E / RHO) / (4 * L)
TORSION = np.sqrt(G * (np.pi * D_CIRCLE**4 / 32) / (RHO * np.pi * D_CIRCLE**4 / 32)) / (4 * L)


def labelled(asm: Assembly, k: int):
    modes = natural_modes(asm, k=k)
    return modes, classify_modes(asm, modes, asm.e_ref)


def nearest(modes, classes, f_ref: float, tol: float):
    """The class of the mode nearest f_ref, which must lie within tol of it."""
    j = int(np.argmin(np.abs(modes.frequencies - f_ref)))
    assert abs(modes.frequencies[j] / f_ref - 1) < tol, (f_ref, modes.frequencies)
    return classes[j]


@cache
def spatial(variant: str, shape: str, up=(0.0, 0.0, 1.0), n_el: int = 12):
    el = ElementType(variant, section="circle" if shape == "circle" else "rectangle")
    section = Section("circle", diameter=D_CIRCLE) if shape == "circle" else Section("rectangle", H, W)
    mesh = straight_line(el, [0.0, 0.0, 0.0], [L, 0.0, 0.0], n_el, Material(E, 0.0, RHO), section, up=up)
    fixed = np.zeros(mesh.n_dof, bool)
    fixed[models.root_dofs(mesh)] = True
    return labelled(Assembly(mesh, fixed), 12)


@pytest.mark.parametrize("variant", ["beam3243", "beam3333"])
def test_spatial_cantilever_bends_in_two_planes_twists_and_stretches(variant):
    """Rectangle H x W (H along r_y = global y): deflection along z bends about the weak axis (I = H W^3/12),
    along y about the strong one; measured within 2.1 % (12 elements) of Euler-Bernoulli (L/H = 25)."""
    modes, classes = spatial(variant, "rectangle")
    b = beta(-1.0, 2)
    for kind, inertia in (("bending_z", WEAK), ("bending_y", STRONG)):
        for f in euler_bernoulli(b, inertia, H * W):
            c = nearest(modes, classes, f, 0.03)
            assert c.label == kind and c.fractions[kind] > 0.99 and c.spurious is None, (f, c)
    c = nearest(modes, classes, AXIAL, 0.02)
    assert c.label == "axial" and c.fractions["axial"] > 0.99, c
    assert {c.label for c in classes} == {"bending_y", "bending_z", "torsion", "axial"}


@pytest.mark.parametrize("variant", ["beam3243", "beam3333"])
def test_circular_shaft_torsion(variant):
    """J = I_p for a circle, so the plane-section continuum beams twist at sqrt(G / rho) / (4 L) exactly; the
    pairs of equal bending frequencies are bending in some mix of the planes."""
    modes, classes = spatial(variant, "circle")
    c = nearest(modes, classes, TORSION, 0.01)
    assert c.label == "torsion" and c.fractions["torsion"] > 0.99, c
    for f in euler_bernoulli(beta(-1.0, 2), np.pi * D_CIRCLE**4 / 64, np.pi * D_CIRCLE**2 / 4):
        j = int(np.argmin(np.abs(modes.frequencies - f)))
        assert classes[j].label in ("bending_y", "bending_z")
        assert classes[j].fractions["bending_y"] + classes[j].fractions["bending_z"] > 0.99


def test_bending_planes_follow_the_section_not_the_global_axes():
    """The same beam built with r_z along global y (up = y, so r_y = up x t = -z): the section turns with its
    frame, and the weak-axis mode (deflection along the width W, along r_z) now moves along global y instead of
    z; it is bending_z in both, a label read off the global axes would swap."""
    f_weak = euler_bernoulli(beta(-1.0, 1), WEAK, H * W)[0]
    for up, axis in (((0.0, 0.0, 1.0), 2), ((0.0, 1.0, 0.0), 1)):
        modes, classes = spatial("beam3243", "rectangle", up=up)
        j = int(np.argmin(np.abs(modes.frequencies - f_weak)))
        tip = modes.shapes[j].reshape(-1, 4, 3)[-1, 0]  # r at the last node
        assert np.argmax(np.abs(tip)) == axis
        assert classes[j].label == "bending_z", (up, classes[j])


def test_planar_beam2d_full_bending_and_axial():
    """beam2d_full, L/H = 25, 16 elements: the two lowest bending frequencies (Euler-Bernoulli, within 2 %)
    and the first axial one."""
    el = ElementType("beam2d_full")
    _mesh, asm = models.cantilever(el, 16, L, Material(E, 0.0, RHO), Section("rectangle", H, W))
    modes, classes = labelled(asm, 8)
    for f in euler_bernoulli(beta(-1.0, 3), STRONG, H * W):
        c = nearest(modes, classes, f, 0.02)
        assert c.label == "bending" and c.fractions["bending"] > 0.99, (f, c)
    c = nearest(modes, classes, AXIAL, 0.01)
    assert c.label == "axial" and c.fractions["axial"] > 0.99, c
    assert set(classes[0].fractions) == {"axial", "bending", "shear", "cross_section"}


@pytest.mark.parametrize("variant, rigid, inertia", [("beam2d_full", 3, STRONG), ("cable2d", 3, STRONG),
                                                     ("geb2d", 3, STRONG), ("beam3243", 6, WEAK),
                                                     ("cable3d", 5, STRONG)])
def test_free_free_beams_have_their_rigid_modes(variant, rigid, inertia):
    """An unsupported beam: 3 rigid motions in the plane, 6 in space, 5 for a spatial cable (it has no twist
    coordinate, so no rotation about its own axis); then the first free-free bending mode (beta L = 4.730; a
    cable's EI is the section's I about the out-of-plane axis, in both of its planes)."""
    el = ElementType(variant)
    mesh = straight_line(el, [0.0] * el.dim, [L] + [0.0] * (el.dim - 1), 8, Material(E, 0.0, RHO),
                         Section("rectangle", H, W))
    modes, classes = labelled(Assembly(mesh, np.zeros(mesh.n_dof, bool)), rigid + 2)
    assert [c.label for c in classes[:rigid]] == ["rigid"] * rigid
    assert all(c.spurious is None for c in classes)
    c = nearest(modes, classes, euler_bernoulli(beta(1.0, 1), inertia, H * W)[0], 0.02)
    assert c.label.startswith("bending"), c


def test_a_pinned_beam_has_one_rigid_mode():
    """beam2d_full with r held at node 0: the rotation about the pin is its one rigid motion."""
    el = ElementType("beam2d_full")
    mesh = straight_line(el, [0.0, 0.0], [L, 0.0], 8, Material(E, 0.0, RHO), Section("rectangle", H, W))
    fixed = np.zeros(mesh.n_dof, bool)
    fixed[[mesh.dof(0, "r", i) for i in range(2)]] = True
    _modes, classes = labelled(Assembly(mesh, fixed), 4)
    assert [c.label for c in classes].count("rigid") == 1 and classes[0].label == "rigid"


def test_a_zero_frequency_that_is_no_rigid_motion_is_spurious():
    """The criterion itself: a cantilever's first bending shape reported at omega = 0 is a zero-energy mode
    that no rigid motion explains (it is flagged, and keeps its bending label); at its own frequency it is not."""
    el = ElementType("beam2d_full")
    _mesh, asm = models.cantilever(el, 8, L, Material(E, 0.0, RHO), Section("rectangle", H, W))
    modes = natural_modes(asm, k=3)
    zeroed = dataclasses.replace(modes, omegas=np.concatenate([[0.0], modes.omegas[1:]]))
    classes = classify_modes(asm, zeroed, asm.e_ref)
    assert classes[0].spurious == "zero-energy" and classes[0].label == "bending"
    assert [c.spurious for c in classify_modes(asm, modes, asm.e_ref)] == [None] * 3


def timoshenko_cantilever(height: float, width: float, nu: float, f_max: float) -> np.ndarray:
    """Hz: roots of the clamped-free Timoshenko frequency determinant below f_max. State (w, w', psi, psi'):
    w'' = psi' - rho A omega^2 / kGA w, psi'' = (kGA (psi - w') - rho I omega^2 psi) / EI; w = psi = 0 at 0,
    psi' = 0 and w' - psi = 0 at L."""
    area, inertia = height * width, width * height**3 / 12
    EI, kGA = E * inertia, 10 * (1 + nu) / (12 + 11 * nu) * E / (2 * (1 + nu)) * area
    rA, rI = RHO * area, RHO * inertia

    def det(omega: float) -> float:
        A = np.array([[0, 1, 0, 0], [-rA * omega**2 / kGA, 0, 0, 1], [0, 0, 0, 1],
                      [0, -kGA / EI, (kGA - rI * omega**2) / EI, 0]])
        P = sla.expm(A * L)
        return P[3, 1] * (P[1, 3] - P[2, 3]) - P[3, 3] * (P[1, 1] - P[2, 1])

    grid = np.linspace(1.0, 2 * np.pi * f_max, 2000)
    values = [det(x) for x in grid]
    return np.array([brentq(det, grid[i], grid[i + 1]) for i in range(len(grid) - 1)
                     if np.sign(values[i]) != np.sign(values[i + 1])]) / (2 * np.pi)


@pytest.mark.parametrize("n_el", [8, 16])
def test_beam2d_svq_slope_only_mode_is_flagged(n_el):
    """beam2d_svq, h/L = 0.25, nu = 0.3: between its bending modes 3 and 4 lies one mode that Timoshenko's beam
    does not have (the first four bending frequencies within 3.5 % of Timoshenko's: measured 2.9 % at most with
    8 elements, 0.7 % with 16; the flagged one > 15 %
    from every one of them, below the cut-off of the second spectrum); it alone is flagged slope-only."""
    height, width, nu = 0.25, 0.05, 0.3
    el = ElementType("beam2d_svq")
    _mesh, asm = models.cantilever(el, n_el, L, Material(E, nu, RHO), Section("rectangle", height, width),
                                  axial_slope=False)
    modes, classes = labelled(asm, 8)
    flagged = [j for j, c in enumerate(classes) if c.spurious]
    assert len(flagged) == 1 and classes[flagged[0]].spurious == "slope-only", classes
    j = flagged[0]
    assert classes[j].slope_free < SLOPE_ONLY
    bending = [i for i, c in enumerate(classes) if c.label == "bending" and not c.spurious]
    assert sum(i < j for i in bending) == 3  # between bending modes 3 and 4
    ref = timoshenko_cantilever(height, width, nu, 4000.0)
    assert len(ref) == 4
    assert np.all(np.abs(modes.frequencies[bending[:4]] / ref - 1) < 0.035), (modes.frequencies, ref)
    assert np.min(np.abs(modes.frequencies[j] / ref - 1)) > 0.15
    assert min(c.slope_free for c in classes if not c.spurious) > 2 * SLOPE_ONLY


PLATE = {"name": "plate", "geometry": {"kind": "rectangle", "a": 1.0, "b": 1.0}, "mesh": {"elements": [8, 8]},
         "material": {"E": E, "nu": 0.0, "rho": RHO}, "section": {"thickness": 0.01},
         "solver": {"kind": "eigen", "modes": 6}}


def plate_model(variant: str, **changes) -> Model:
    return Model.from_scene(Scene.from_dict(PLATE | {"element": {"variant": variant}} | changes))


def test_simply_supported_plate_bends():
    """plate3433, a/h = 100: f_11 and the pair f_12 = f_21 (Kirchhoff, within 1 %) bend."""
    supports = [{"edge": edge, "kind": "simple"} for edge in ("x0", "x1", "y0", "y1")]
    model = plate_model("plate3433", support=supports)
    modes, classes = labelled(model.assembly, 3)
    D = E * 0.01**3 / 12
    for m, n in ((1, 1), (1, 2)):
        c = nearest(modes, classes, np.pi / 2 * (m**2 + n**2) * np.sqrt(D / (RHO * 0.01)), 0.01)
        assert c.label == "bending" and c.fractions["bending"] > 0.99, c
    assert set(classes[0].fractions) == {"membrane", "bending"}  # no section vector: no shear, no thickness


def test_plate_strip_in_plane_modes_are_membrane():
    """plate3443 strip 1 x 0.25 m with its out-of-plane motion held (r.z and the in-plane gradients' z, r_z's
    in-plane components) and edge x0 clamped: it vibrates in its plane, as a rod (f = sqrt(E / rho) / (4 a),
    exact for nu = 0) and as a cantilever bending in the plane (Euler-Bernoulli with I = t b^3 / 12)."""
    model = plate_model("plate3443", geometry={"kind": "rectangle", "a": 1.0, "b": 0.25},
                        mesh={"elements": [8, 2]}, section={"thickness": 0.05})
    mesh = model.mesh
    fixed = np.zeros(mesh.n_dof, bool)
    for k in range(mesh.n_nodes):
        fixed[[mesh.dof(k, v, 2) for v in ("r", "r_x", "r_y")] + [mesh.dof(k, "r_z", i) for i in (0, 1)]] = True
    for k in mesh.edge_nodes("x0"):
        fixed[[mesh.dof(int(k), v, i) for v in ("r", "r_x", "r_y", "r_z") for i in range(3)]] = True
    modes, classes = labelled(Assembly(mesh, fixed), 4)
    for f in (AXIAL, euler_bernoulli(beta(-1.0, 1), 0.05 * 0.25**3 / 12, 0.05 * 0.25)[0]):
        c = nearest(modes, classes, f, 0.02)
        assert c.label == "membrane" and c.fractions["membrane"] > 0.99, (f, c)


def test_plate_director_modes_are_shear_and_thickness():
    """plate3443 with r, r_x, r_y held at every node, only r_z free: the uniform director modes, transverse
    shear at sqrt(12 G / rho) / (2 pi h) and thickness stretch at sqrt(12 E / rho) / (2 pi h)."""
    h = 0.05
    model = plate_model("plate3443", geometry={"kind": "rectangle", "a": 1.0, "b": 0.25},
                        mesh={"elements": [4, 1]}, section={"thickness": h})
    mesh = model.mesh
    fixed = np.ones(mesh.n_dof, bool)
    fixed[[mesh.dof(k, "r_z", i) for k in range(mesh.n_nodes) for i in range(3)]] = False
    modes, classes = labelled(Assembly(mesh, fixed), int((~fixed).sum()))
    for f, kind in ((np.sqrt(12 * G / RHO) / (2 * np.pi * h), "shear"),
                    (np.sqrt(12 * E / RHO) / (2 * np.pi * h), "thickness")):
        c = nearest(modes, classes, f, 1e-3)
        assert c.label == kind and c.fractions[kind] > 0.99, (kind, c)


def test_free_plate_has_six_rigid_modes():
    _modes, classes = labelled(plate_model("plate3443", mesh={"elements": [4, 4]}).assembly, 7)
    assert [c.label for c in classes] == ["rigid"] * 6 + ["bending"]


def test_eigen_scene_writes_the_labels(tmp_path):
    """scenes/cantilever_modes.toml: six bending modes (its first axial mode, 1283.78 Hz, lies above them) in
    results.json, the printed table and the plot titles' source."""
    lines: list[str] = []
    scene = Scene.from_toml("scenes/cantilever_modes.toml")
    run_scene(dataclasses.replace(scene, output=dataclasses.replace(scene.output, plot=False)),
                               tmp_path, log=lambda *a, **k: lines.append(" ".join(map(str, a))))
    data = json.loads((tmp_path / "results.json").read_text())
    assert [c["label"] for c in data["classification"]] == ["bending"] * 6
    assert all(c["spurious"] is None and c["fractions"]["bending"] > 0.99 for c in data["classification"])
    table = [line for line in lines if line.strip().startswith(("1 ", "6 "))]
    assert len(table) == 2 and all("bending" in line for line in table), lines
