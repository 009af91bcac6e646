"""Convergence study of beam2d_full on small-deflection cantilevers: Poisson and shear locking, as they are.

Run as ``python benchmarks/locking_beam2d_full.py``. Prints the tables and writes
``docs/studies/beam2d_full_convergence.md`` (tables and the text that reads them, with the measured numbers
filled in). Nothing here is timed or dated, so the file is the same on every machine.

Setup: cantilever of length L = 2 m along x, E = 2.07e11 Pa, width (out of plane) T = 0.1 m, heights
H = 0.02 m (L/H = 100) and H = 0.5 m (L/H = 4). Clamp: all of r, r_x, r_y fixed at node 0. Tip load: a
transverse force P = 1e-6 L * 3 E I / L^3 on "r" of the tip node (on the centreline), so that the
Euler-Bernoulli deflection is 1e-6 L and the response is linear to about 1e-6. Solved with the library's
load-stepped Newton (``solve_static``), which at this load is one linear solve plus a check.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study.models import cantilever, cowper

LENGTH = 2.0
YOUNG = 2.07e11
WIDTH = 0.1
SECTIONS = (("slender", 0.02), ("thick", 0.5))
NUS = (0.0, 0.3)
HYPOTHESES = ("plane_stress", "plane_strain")
QUADRATURES = (None, (5, 2))  # None: the element's default, [5, 3]
MESHES = (1, 2, 4, 8, 16, 32, 64)
FULL_CLAMP = ("r", "r_x", "r_y")
OUTPUT = Path(__file__).resolve().parents[1] / "docs" / "studies" / "beam2d_full_convergence.md"


def tip_load(height: float) -> float:
    """P such that the Euler-Bernoulli tip deflection (with E) is 1e-6 L."""
    inertia = WIDTH * height**3 / 12
    return 1e-6 * LENGTH * 3 * YOUNG * inertia / LENGTH**3


def tip_deflection(height: float, nu: float, hypothesis: str, n_el: int, quadrature=None,
                   clamp: tuple[str, ...] = FULL_CLAMP, top_fibre: bool = False, options=None) -> float:
    """Downward tip deflection of the centreline node under the tip load P.

    clamp: the nodal vectors fixed (both components) at the root node. top_fibre: apply P at the top fibre
    y = +H/2 of the end section instead of the centreline (virtual work P . (dr + H/2 dr_y), i.e. P on "r"
    and H/2 P on "r_y").
    """
    quad = None if quadrature is None else {"continuum": list(quadrature)}
    options = dict(options or {})  # the material law, if any, under "law"
    law = options.pop("law", None)
    element = ElementType("beam2d_full", {"hypothesis": hypothesis, **options}, quadrature=quad, law=law)
    mesh, asm = cantilever(element, n_el, LENGTH, Material(YOUNG, nu, 0.0),
                           Section("rectangle", height=height, width=WIDTH), vectors=clamp)
    load = tip_load(height)
    loads = LoadSet(mesh)
    loads.add_force(n_el, [0.0, -load])
    if top_fibre:
        loads.add_force(n_el, [0.0, -load * height / 2], vector="r_y")
    result = solve_static(asm, loads, StaticSettings(), length_scale=LENGTH)
    if not result.converged:
        raise RuntimeError(f"H = {height}, nu = {nu}, {hypothesis}, {n_el} elements: {result.message}")
    return -(mesh.node_values(result.e)[n_el, 0, 1] - mesh.nodes[n_el, 0, 1])


def bending_modulus(nu: float, hypothesis: str) -> float:
    """The beam-theory bending modulus: E in plane stress, the plate-like E / (1 - nu^2) in plane strain."""
    return YOUNG if hypothesis == "plane_stress" else YOUNG / (1 - nu**2)


def locked_bending_modulus(nu: float, hypothesis: str) -> float:
    """Axial stiffness sigma_xx / eps_xx when the transverse normal strain is held at zero: what bending sees
    if the element cannot contract across the height (E / (1 - nu^2) in plane stress, lambda + 2 mu in plane
    strain)."""
    if hypothesis == "plane_stress":
        return YOUNG / (1 - nu**2)
    return YOUNG * (1 - nu) / ((1 + nu) * (1 - 2 * nu))


def references(height: float, nu: float, hypothesis: str) -> dict[str, float]:
    """Beam-theory tip deflections under P: Euler-Bernoulli, Timoshenko with Cowper's kappa, Timoshenko with
    kappa = 1 (a section that stays plane: shear strain uniform over the height), and the 'locked' model
    (Timoshenko, kappa = 1, with the locked bending modulus)."""
    load, area, inertia = tip_load(height), WIDTH * height, WIDTH * height**3 / 12
    shear = YOUNG / (2 * (1 + nu))
    bending = load * LENGTH**3 / (3 * bending_modulus(nu, hypothesis) * inertia)
    plane_shear = load * LENGTH / (shear * area)
    return {
        "EB": bending,
        "Timoshenko": bending + plane_shear / cowper(nu),
        "Timoshenko k=1": bending + plane_shear,
        "locked": load * LENGTH**3 / (3 * locked_bending_modulus(nu, hypothesis) * inertia) + plane_shear,
    }


def quad_label(quadrature) -> str:
    return "default [5, 3]" if quadrature is None else f"[{quadrature[0]}, {quadrature[1]}]"


def main_study() -> list[dict]:
    rows = []
    for name, height in SECTIONS:
        # slender: the shear deflection is < 1e-4 of the bending one, so Euler-Bernoulli is the reference;
        # thick: it is ~4-5 %, so Timoshenko with Cowper's coefficient is.
        ref_name = "EB" if name == "slender" else "Timoshenko"
        for nu in NUS:
            for hypothesis in HYPOTHESES:
                refs = references(height, nu, hypothesis)
                for quadrature in QUADRATURES:
                    deflections = [tip_deflection(height, nu, hypothesis, n, quadrature) for n in MESHES]
                    rows.append({"section": name, "H": height, "nu": nu, "hypothesis": hypothesis,
                                 "quadrature": quadrature, "reference": ref_name, "refs": refs,
                                 "deflections": deflections,
                                 "ratios": [d / refs[ref_name] for d in deflections]})
    return rows


def sensitivity_study() -> list[dict]:
    """Plane stress, default quadrature: clamp, load point and slenderness."""
    thick = dict(SECTIONS)["thick"]
    cases = [
        ("L/H = 4, nu = 0, study setup", thick, 0.0, {}, "Timoshenko"),
        ("L/H = 4, nu = 0, root r_x free (only r, r_y fixed)", thick, 0.0, {"clamp": ("r", "r_y")},
         "Timoshenko"),
        ("L/H = 4, nu = 0, load at the top fibre y = +H/2", thick, 0.0, {"top_fibre": True}, "Timoshenko"),
    ]
    cases += [(f"L/H = {ratio}, nu = 0, study setup", LENGTH / ratio, 0.0, {}, "Timoshenko k=1")
              for ratio in (4, 10, 100, 1000)]
    rows = []
    for label, height, nu, kwargs, ref_name in cases:
        refs = references(height, nu, "plane_stress")
        deflections = [tip_deflection(height, nu, "plane_stress", n, **kwargs) for n in MESHES]
        rows.append({"label": label, "reference": ref_name, "H": height, "nu": nu, "refs": refs,
                     "ratios": [d / refs[ref_name] for d in deflections]})
    return rows


def markdown_table(header: list[str], body: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in body]
    return "\n".join(lines)


def main_table(rows: list[dict]) -> str:
    header = ["section", "nu", "hypothesis", "quadrature", "reference"] + [f"{n} el" for n in MESHES]
    ref_text = {"EB": "EB", "Timoshenko": "Timoshenko (Cowper)"}
    body = [[f"{r['section']} (L/H = {LENGTH / r['H']:g})", f"{r['nu']:g}", r["hypothesis"].replace("_", " "),
             quad_label(r["quadrature"]), ref_text[r["reference"]]] + [f"{x:.4f}" for x in r["ratios"]]
            for r in rows]
    return markdown_table(header, body)


def sensitivity_table(rows: list[dict]) -> str:
    header = ["case (plane stress, default quadrature)", "reference"] + [f"{n} el" for n in MESHES]
    ref_text = {"Timoshenko": "Timoshenko (Cowper)", "Timoshenko k=1": "Timoshenko (kappa = 1)"}
    body = [[r["label"], ref_text[r["reference"]]] + [f"{x:.4f}" for x in r["ratios"]] for r in rows]
    return markdown_table(header, body)


def find(rows, section, nu, hypothesis, quadrature=None) -> dict:
    return next(r for r in rows if (r["section"], r["nu"], r["hypothesis"], r["quadrature"])
                == (section, nu, hypothesis, quadrature))


def relative_spread(a: list[float], b: list[float]) -> float:
    return max(abs(x - y) / abs(y) for x, y in zip(a, b))


def bound(x: float) -> str:
    """A machine-independent statement of a roundoff-sized number: the next power of ten above it."""
    return f"below 1e{int(np.floor(np.log10(max(x, 1e-16)))) + 1}"


def reading(rows: list[dict], sens: list[dict]) -> str:
    """The text that reads the tables; every number in it is taken from the runs above."""
    nu = NUS[1]
    s0 = find(rows, "slender", 0.0, "plane_stress")
    s3 = find(rows, "slender", nu, "plane_stress")
    e3 = find(rows, "slender", nu, "plane_strain")
    t0 = find(rows, "thick", 0.0, "plane_stress")
    t3 = find(rows, "thick", nu, "plane_stress")
    t3e = find(rows, "thick", nu, "plane_strain")
    i64 = MESHES.index(64)
    quad_spread = max(relative_spread(find(rows, r["section"], r["nu"], r["hypothesis"])["deflections"],
                                      find(rows, r["section"], r["nu"], r["hypothesis"], QUADRATURES[1])
                                      ["deflections"]) for r in rows)
    law_spread = max(relative_spread(find(rows, name, 0.0, "plane_stress", q)["deflections"],
                                     find(rows, name, 0.0, "plane_strain", q)["deflections"])
                     for name, _ in SECTIONS for q in QUADRATURES)
    errors = [1 - x for x in s0["ratios"]]
    slender_limit = s0["refs"]["Timoshenko k=1"] / s0["refs"]["EB"]
    thick_limit = t0["refs"]["Timoshenko k=1"] / t0["refs"]["Timoshenko"]
    pred_s3 = s3["refs"]["locked"] / s3["refs"]["EB"]
    pred_e3 = e3["refs"]["locked"] / e3["refs"]["EB"]
    pred_t3 = t3["refs"]["locked"] / t3["refs"]["Timoshenko"]
    pred_t3e = t3e["refs"]["locked"] / t3e["refs"]["Timoshenko"]
    sweep = [r for r in sens if r["reference"] == "Timoshenko k=1"]
    clamp = next(r for r in sens if "r_x free" in r["label"])
    fibre = next(r for r in sens if "top fibre" in r["label"])
    base = sens[0]
    shear_share = [r["refs"]["Timoshenko"] / r["refs"]["EB"] - 1 for r in rows if r["section"] == "thick"]
    text = f"""\
**References.** Slender rows are compared with Euler-Bernoulli, delta = P L^3 / (3 E_b I): at L/H = 100
the Timoshenko shear term is below 1e-4 of the bending one ({slender_limit - 1:.1e} with kappa = 1), under
the last digit that matters here. Thick rows are compared with Timoshenko, delta = P L^3 / (3 E_b I) +
P L / (kappa G A), with Cowper's kappa = 10(1+nu)/(12+11nu) and G = E/(2(1+nu)); at L/H = 4 the shear term
is {100 * min(shear_share):.1f} % to {100 * max(shear_share):.1f} % of the bending one.
E_b = E in plane stress and the plate-like
E/(1-nu^2) in plane strain (the out-of-plane strain is held at zero; G is the same in both). The same force
P (computed with E) is applied in every case, so a ratio below 1 means the element is too stiff.

**nu = 0: the element converges, and it has no Poisson locking to show.** Plane stress and plane strain
coincide at nu = 0 (largest relative difference over all nu = 0 runs: {bound(law_spread)}). On the slender
beam the ratio is {s0['ratios'][0]:.4f} with one element, and the error 1 - ratio is
{', '.join(f'{x:.2e}' for x in errors[1:5])} for 2, 4, 8, 16 elements: it falls by about 4 per halving of the
element, second order, and reaches {s0['ratios'][i64]:.5f} at 64 elements (the limit is about
{slender_limit:.5f}, the shear deflection of a section that stays plane). On the thick beam the ratio
against Timoshenko with Cowper's kappa levels off at {t0['ratios'][i64]:.4f}, not at 1: the element is linear
across the height, so its sections stay plane and its shear strain is uniform over the height, which is
Timoshenko's model with kappa = 1 rather than Cowper's {cowper(0.0):.4f}; Timoshenko with kappa = 1 gives
{thick_limit:.4f} of the Cowper value, which is where the column goes.

**Shear locking on few elements.** A single element gives 3/4 of the deflection
({s0['ratios'][0]:.4f} on the slender beam) although the exact Euler-Bernoulli deflection, a cubic, is in its
span. The transverse shear strain is r_x·r_y: r_y, linear along the element, cannot turn with the
quadratic slope of a cubic deflection, so a cubic deflection carries shear strain, and on a slender beam
the shear stiffness (proportional to H) outweighs the bending stiffness (proportional to H^3) and suppresses
it: the element is left with a deflection whose slope r_y can follow, a constant curvature per element,
which under the linear moment of a tip load gives 1 - 1/(4n^2) at n elements (0.75, 0.9375, 0.9844, ...).
The sensitivity table shows this is where the locking stops: against the element's own limit (Timoshenko,
kappa = 1) the one-element ratio is {', '.join(f"{r['ratios'][0]:.4f}" for r in sweep)} for
L/H = 4, 10, 100, 1000. It does not get worse with slenderness -- the cubic mode is lost, not the bending
itself -- so it is the mild form of shear locking, a 25 % error on one element that refinement removes at
second order, not the catastrophic form of a ratio that goes to zero as L/H grows.

**Poisson locking with nu = 0.3.** The ratio converges, but to a wrong value below 1. Slender, plane stress:
{s3['ratios'][i64]:.4f} at 64 elements ({s3['ratios'][i64] / s0['ratios'][i64]:.4f} of the nu = 0 value, and
1 - nu^2 = {1 - nu**2:.4f}); plane strain: {e3['ratios'][i64]:.4f}. Under bending, eps_xx varies linearly
with y, and a free section contracts with eps_yy = -nu eps_xx (plane stress; -nu/(1-nu) eps_xx in plane
strain), also linear in y. The element is linear in y, so r_y and with it eps_yy = (r_y·r_y - 1)/2 are
constant across the height: the contraction that varies with y cannot be represented, the linearly varying
part of eps_yy is held at zero, and the transverse stress this creates stiffens the bending. With eps_yy = 0
the bending modulus becomes E/(1-nu^2) instead of E in plane stress, and lambda + 2mu instead of
E/(1-nu^2) in plane strain, which predicts {pred_s3:.4f} and {pred_e3:.4f} for the slender rows (measured
{s3['ratios'][i64]:.4f} and {e3['ratios'][i64]:.4f} at 64 elements, still rising by about 1e-4 per halving)
and {pred_t3:.4f} and {pred_t3e:.4f} for the thick rows (measured
{t3['ratios'][i64]:.4f} and {t3e['ratios'][i64]:.4f} at 64 elements). The error does not shrink with
refinement: it is in the interpolation across the height, which refinement along the beam does not change.

**Quadrature.** The [5, 2] rows equal the default [5, 3] rows (largest relative difference
{bound(quad_spread)}). This is expected at small deflection: the strains are linear in y and the energy
quadratic, which two Gauss points across the height integrate exactly, and along x the energy is of a degree
three points already integrate. So two points across the height are not a reduced integration here, and they
do not touch the Poisson locking.

**Clamp and load point.** For a 2D continuum both matter on a thick beam: a clamp that holds the whole root
section stops it from warping and contracting and stiffens the beam against the shear-flexible beam theory,
and an end load put on one point rather than spread over the end section adds a local field near it. The
clamp used here fixes r, r_x and r_y at the root node, so the root section cannot move, turn, stretch or
contract, and its centreline cannot shear (r_x fixed) or stretch. For this element the measured effect is
small: freeing r_x at the root (a Timoshenko-like clamp: only r and r_y fixed) changes the thick, nu = 0
ratio from {base['ratios'][0]:.4f} to {clamp['ratios'][0]:.4f} on one element and from
{base['ratios'][i64]:.5f} to {clamp['ratios'][i64]:.5f} at 64 elements: a difference that shrinks with
refinement ({abs(clamp['ratios'][0] / base['ratios'][0] - 1):.1e} relative on one element,
{abs(clamp['ratios'][i64] / base['ratios'][i64] - 1):.1e} on 64). The load is a
force on r of the tip node, on the centreline. Because the element is linear across the height, an end
traction distributed symmetrically over the section loads only r (its work on r_y, int t y dA, is zero): it is
exactly the centreline force. Even putting the whole load at the top fibre (force also on r_y) changes the
thick ratio by {abs(fibre['ratios'][i64] - base['ratios'][i64]) / base['ratios'][i64]:.0e} relative at 64
elements. What keeps the thick beam off the Cowper value is the plane-section kinematics of the element,
not the clamp or the load point, and these two choices would need revisiting with an element that can warp.
"""
    paragraphs = [" ".join(p.split()) for p in text.split("\n\n")]
    return "\n\n".join(textwrap.fill(p, width=110, break_on_hyphens=False) for p in paragraphs) + "\n"


REMEDIES = [("locked: svk, poisson = full", {}), ("remedy: poisson = centerline", {"poisson": "centerline"}),
            ("diagonal D (not generally recommended)", {"law": "diagonal"})]


def remedy_table() -> str:
    """nu = 0.3, plane stress: the element as locked, with Publication III's centre-line integration of the
    Poisson part, and with the Poisson-neglected diagonal D; slender against EB, thick against Timoshenko
    with kappa = 1 (the element's plane sections)."""
    nu = 0.3
    body = []
    for name, height in (("slender", 0.02), ("thick", 0.5)):
        inertia = WIDTH * height**3 / 12
        shear = 0.0 if name == "slender" else tip_load(height) * LENGTH / (YOUNG / (2 * (1 + nu)) * WIDTH * height)
        ref = tip_load(height) * LENGTH**3 / (3 * YOUNG * inertia) + shear
        for label, options in REMEDIES:
            ratios = [tip_deflection(height, nu, "plane_stress", n, options=options) / ref for n in MESHES]
            body.append([f"{name} (L/H = {LENGTH / height:g})", label,
                         "EB" if name == "slender" else "Timoshenko k=1"] + [f"{x:.4f}" for x in ratios])
    return markdown_table(["section", "element", "reference"] + [f"{n} el" for n in MESHES], body)


def document(rows: list[dict], sens: list[dict]) -> str:
    return f"""\
# beam2d_full: convergence on small-deflection cantilevers (Poisson and shear locking)

Produced by `benchmarks/locking_beam2d_full.py` (do not edit by hand; rerun the script). The numbers are
ratios of deterministic solves, given to 4 decimals; they carry no date or timing and do not depend on the
machine.

Cantilever L = {LENGTH:g} m, E = {YOUNG:.3g} Pa, width (out of plane) T = {WIDTH:g} m, height H = 0.02 m
(slender, L/H = 100) or 0.5 m (thick, L/H = 4); `beam2d_full` elements of equal length. Clamp: r, r_x and r_y
fixed at the root node (6 DOFs). Load: a transverse force P = 1e-6 L * 3EI/L^3 (with E) on r of the tip node
(the centreline), so the deflection is about 1e-6 L and the response linear. Solved with `solve_static`.
Entries: tip deflection of the centreline, delta_FE / delta_ref.

## Tip deflection ratio delta_FE / delta_ref

{main_table(rows)}

## Sensitivity checks (plane stress, default quadrature)

{sensitivity_table(sens)}

## Reading the tables

{reading(rows, sens)}

## Remedies (nu = 0.3, plane stress)

{remedy_table()}

The centre-line integration (option `poisson = "centerline"`, Publication III) integrates the nu-free part
E/2 E:E over the section and the rest of the energy on the centre line only, where the bending strains
vanish: Poisson locking disappears and the slender beam converges to Euler-Bernoulli like the nu = 0
element; the thick one to Timoshenko with plane sections. The diagonal D gives the same bending by dropping
Poisson's coupling altogether (tests/test_poisson_remedy.py)."""


def main() -> None:
    rows = main_study()
    sens = sensitivity_study()
    text = document(rows, sens)
    print(main_table(rows))
    print()
    print(sensitivity_table(sens))
    OUTPUT.parent.mkdir(parents=True, exist_ok=True)
    OUTPUT.write_text(text)
    print(f"\nwrote {OUTPUT}")


if __name__ == "__main__":
    main()
