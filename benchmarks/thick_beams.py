"""Thick beams: each continuum beam and law against Timoshenko's beam with Cowper's shear coefficient and
Saint-Venant's torsion (issue 13) -- the model error of the plain continuum beside the law timoshenko.

Run as ``python benchmarks/thick_beams.py``. Writes ``docs/studies/thick_beams.md`` from this run's numbers
(nothing is timed, so the output is the same on every machine).

Cantilever L = 1 m along x, rectangular section H = h L high (y, the plane of the force) and T = H / 2 wide
(z), E = 2.1e11 Pa, nu = 0.3, rho = 7850 kg/m^3; clamp: r and the section's gradients of the root node (r_x
free: the axis may shear). Entries, at converged meshes (beam2d_full and beam3243 64 elements, beam2d_linear 128,
beam3333 16):

- deflection: tip deflection under a small tip force along y over P L^3 / (3 E I) + P L / (k_s G A), k_s
  Cowper's 10 (1 + nu) / (12 + 11 nu);
- f1, f3: the first and third bending frequencies in the x-y plane (the modes ancfgen.post.modes labels so)
  over Timoshenko's with Cowper's k_s and rotary inertia rho I (ancfgen.study.beam_theory, collocation);
- twist (spatial beams): the tip's twist under a small torque about x (a spatial nodal moment) over
  M L / (G J), J Saint-Venant's (the rectangle's series; Prandtl's stress function agrees to 1e-6,
  tests/test_timoshenko_law.py).

Laws: svk (the plain continuum, St. Venant-Kirchhoff), diagonal (Poisson's coupling dropped), timoshenko
(symbolic/materials/timoshenko.py); the planar beams in plane stress.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section
from ancfgen.post.modes import classify_modes
from ancfgen.solvers.eigen import natural_modes
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study.beam_theory import timoshenko_omegas
from ancfgen.study.models import cantilever, cowper

ROOT = Path(__file__).resolve().parents[1]
OUTPUT = ROOT / "docs" / "studies" / "thick_beams.md"
L, E, NU, RHO = 1.0, 2.1e11, 0.3, 7850.0
G, KS = E / (2 * (1 + NU)), cowper(NU)
HEIGHTS = (0.05, 0.1, 0.25)
ELEMENTS = {"beam2d_full": 64, "beam2d_linear": 128, "beam3243": 64, "beam3333": 16}
LAWS = ("svk", "diagonal", "timoshenko")


def _cantilever(variant: str, law: str, section: Section):
    """The beam and its assembly, clamped at the root: r and the section's gradients (r_x free: the axis may
    shear)."""
    options = {"hypothesis": "plane_stress"} if variant in ("beam2d_full", "beam2d_linear") else {}
    el = ElementType(variant, options, law=law)
    return cantilever(el, ELEMENTS[variant], L, Material(E, NU, RHO, law=law), section,
                      vectors=[v for v in el.node_vectors if v != "r_x"])


def _static(m, asm: Assembly, add) -> np.ndarray:
    loads = LoadSet(m)
    add(loads)
    r = solve_static(asm, loads, StaticSettings(), length_scale=L)
    if not r.converged:
        raise RuntimeError(r.message)
    return m.node_values(r.e)[m.end_node]


def entries(variant: str, law: str, h: float) -> dict[str, float]:
    section = Section("rectangle", h * L, h * L / 2)
    A, I = section.area, section.inertia
    m, asm = _cantilever(variant, law, section)
    dim = m.element.dim
    P = 1e-6 * 3 * E * I / L**3
    tip = _static(m, asm, lambda loads: loads.add_force(m.end_node, [0.0, P] + [0.0] * (dim - 2)))
    out = {"deflection": tip[0, 1] / (P * L**3 / (3 * E * I) + P * L / (KS * G * A))}
    modes = natural_modes(asm, k=16)
    plane = "bending_y" if dim == 3 else "bending"
    omegas = [w for w, c in zip(modes.omegas, classify_modes(asm, modes, m.e_ref)) if c.label == plane]
    ref = timoshenko_omegas("cantilever", L, E * I, KS * G * A, RHO * A, RHO * I, count=3)
    out["f1"], out["f3"] = omegas[0] / ref[0], omegas[2] / ref[2]
    if dim == 3:
        J = section.saint_venant_constant
        M = 1e-4 * G * J / L
        tip = _static(m, asm, lambda loads: loads.add_spatial_moment(m.end_node, [M, 0.0, 0.0]))
        r_y = tip[m.element.node_vectors.index("r_y")]
        out["twist"] = np.arctan2(r_y[2], r_y[1]) / (M * L / (G * J))
    return out


def run() -> dict:
    results = {}
    for variant in ELEMENTS:
        for law in LAWS:
            for h in HEIGHTS:
                results[variant, law, h] = entries(variant, law, h)
                print(variant, law, h, {k: f"{v:.5f}" for k, v in results[variant, law, h].items()}, flush=True)
    return results


def report(results: dict) -> str:
    lines = ["# Thick beams: the continuum laws against Timoshenko with Cowper's k_s and Saint-Venant's J", "",
             "> written by `python benchmarks/thick_beams.py` from the run's numbers — do not edit", "",
             ("Cantilever L = 1 m, rectangle H = h L (y) by T = H / 2 (z), E = 2.1e11 Pa, nu = 0.3; converged "
              "meshes (beam2d_full and beam3243 64 elements, beam2d_linear 128, beam3333 16); ratios to beam theory (the "
              "script's docstring says how each is obtained)."), ""]
    titles = {"deflection": "Tip deflection / Timoshenko with Cowper's k_s",
              "f1": "First bending frequency / Timoshenko's (Cowper's k_s, rotary inertia)",
              "f3": "Third bending frequency / Timoshenko's", "twist": "Tip twist / M L / (G J)"}
    for key, title in titles.items():
        lines += [f"## {title}", "", "| variant | law | " + " | ".join(f"h/L = {h}" for h in HEIGHTS) + " |",
                  "| --- | --- |" + " ---: |" * len(HEIGHTS)]
        for variant in ELEMENTS:
            for law in LAWS:
                row = [results[variant, law, h].get(key) for h in HEIGHTS]
                if row[0] is not None:
                    lines.append(f"| {variant} | {law} | " + " | ".join(f"{x:.5f}" for x in row) + " |")
        lines.append("")
    return "\n".join(lines) + FINDINGS


FINDINGS = """
## Findings

- The plain continuum (svk) misses beam theory by a model error that no mesh removes: in 3D the linear section
  locks in Poisson's effect (deflection 0.743-0.748, first frequency 1.15-1.16), in the plane (plane stress)
  by about 1 - nu^2 (0.907-0.910); its shear stiffness is G A (k_s = 1) and its torsional stiffness G I_p, so
  the 2 : 1 rectangle twists 0.54-0.55 of Saint-Venant's angle (J / I_p = 0.549).
- The diagonal law removes Poisson's coupling, so bending is E I; it keeps k_s = 1 -- the deflection 0.7 % short
  and the third frequency 3.6 % high at h/L = 0.25 -- and G I_p (the same twist as svk).
- beam2d_linear's plain laws coincide (svk = diagonal: its Poisson coupling sits on the centre line, where
  bending does not reach it) and miss only by k_s = 1: deflection 0.993 and third frequency 1.035 at
  h/L = 0.25.
- The law timoshenko meets all three to the mesh's discretization error: deflection 1 - 6e-5 for the cubic
  beams at 64 elements (they converge as 1 - 1/(4 n^2)), 1 - 2e-5 for beam2d_linear at 128 and 1 - 1e-9 for
  beam3333, frequencies within 7.5e-4, twist 1 - 2e-9 -- each half of the torque on r_y and r_z meets half of
  G J, so the section turns without distorting.
"""


def main() -> None:
    results = run()
    OUTPUT.write_text(report(results))
    print(f"wrote {OUTPUT}")


if __name__ == "__main__":
    sys.exit(main())
