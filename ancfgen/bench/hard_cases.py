"""Hard cases (issue 5, item 6): slenderness 1e4, two turns of roll-up, nu = 0.49, long-time energy, extreme
time steps, tight and loose tolerances -- their set-ups, which tests/test_hard_cases.py asserts on, and the
report that runs each with heavier sweeps and writes docs/benchmarks/hard_cases.md (converged, Newton
iterations, steps, wall time, error against the reference, the solver's message). Run: ``ancfgen bench
hard_cases``.

References are independent: the elastica (``ancfgen.study.elastica``), closed forms (circle of the pure
moment, Euler-Bernoulli with the locking factors), and the energy conservation of the exact system.
"""

from __future__ import annotations

import math
import platform
import sys
import time

import numpy as np

from ancfgen.bench.common import DOCS, finish, report_parser
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Mesh, Section, straight_line
from ancfgen.solvers.dynamics import DynamicResult, DynamicSettings, State, StepInfo, integrate
from ancfgen.solvers.static import StaticResult, StaticSettings, solve_static
from ancfgen.study import models
from ancfgen.study.elastica import cantilever_tip

L, E, WIDTH = 2.0, 2.07e11, 0.1
# root clamps: every nodal vector of node 0 (cable2d r, r_x; beam2d_full r, r_x, r_y; beam2d_linear r, r_y;
# GEB x, y, theta), beam2d_svq r, r_y and only the transverse component of r_x
AXIAL_SLOPE_FREE = {"beam2d_svq"}


def clamped(variant: str, n_el: int, height: float, nu: float = 0.0, options: dict | None = None,
            length: float = L) -> tuple[Mesh, Assembly, LoadSet]:
    """The cantilever of ``variant`` (L = ``length``, E, width WIDTH, no mass), its root clamp, no loads yet."""
    m, asm = models.cantilever(ElementType(variant, options), n_el, length, Material(E, nu, 0.0),
                               Section("rectangle", height, WIDTH), axial_slope=variant not in AXIAL_SLOPE_FREE)
    return m, asm, LoadSet(m)


def slender_cantilever(variant: str, slenderness: float, n_el: int = 256, load: float = 3.0,
                       settings: StaticSettings | None = None) -> tuple[float, StaticResult, tuple]:
    """Dead tip load P L^2 / EI = load on a cantilever of L/H = slenderness; returns the tip error against the
    elastica (extensible; with the element's shear stiffness GA k for the shear-deformable ones) and the result."""
    H = L / slenderness
    options = {"poisson": "centerline"} if variant == "beam2d_full" else None
    m, asm, loads = clamped(variant, n_el, H, options=options)
    EI, EA = E * WIDTH * H**3 / 12, E * WIDTH * H
    P = load * EI / L**2
    loads.add_force(m.end_node, [0.0, -P])
    result = solve_static(asm, loads, settings or StaticSettings(), length_scale=L)
    GAs = {"cable2d": math.inf, "beam2d_svq": 10 / 12 * E / 2 * WIDTH * H, "beam2d_full": E / 2 * WIDTH * H}[variant]
    ref = np.array(cantilever_tip(L, EI, EA, 0.0, -P, GAs=GAs))
    tip = m.node_values(result.e)[m.end_node, 0, :2]
    return float(np.linalg.norm(tip - ref)) / L, result, (m, asm, loads)


def roundoff_floor_and_tolerance(asm: Assembly, loads: LoadSet, e: np.ndarray) -> tuple[float, float]:
    """At a converged state: the residual's round-off floor 100 eps | |K| |e| | (static.py) against the
    relative part of the residual test rtol_residual |F| (StaticSettings default 1e-10)."""
    Q, K, _ = asm.internal(e)
    floor = 100 * np.finfo(float).eps * np.linalg.norm(abs(K) @ np.abs(e[asm.free]))
    return float(floor), float(1e-10 * max(np.linalg.norm(loads.force(e)[asm.free]), np.linalg.norm(Q)))


def pendulum(n_el: int = 8, height: float = 0.01, h: float = 1e-3, t_end: float = 0.1,
             **settings) -> tuple[DynamicResult, float, Mesh]:
    """cable2d pendulum (tests/test_dynamics.py): L = 1 m, E = 2e8 Pa, rho = 7850, square section of side
    ``height``, pinned at (0, 0), released from the horizontal under gravity. Returns the result and the total
    energy (kinetic + strain + gravity; zero at the start, conserved by the exact system) over m g L / 2."""
    m, asm, loads, cs = models.pendulum(ElementType("cable2d"), n_el, Material(2e8, 0.0, 7850.0),
                                        Section("rectangle", height, height))
    r = integrate(asm, loads, cs, DynamicSettings(t_end=t_end, h=h, **{"rho_inf": 1.0, **settings}))
    st = r.state
    M, F = asm.mass_matrix(), loads.force(m.e_ref)
    energy = 0.5 * st.v @ (M @ st.v) + asm.strain_energy(st.q) - F @ (st.q - m.e_ref)
    return r, energy / (7850.0 * height**2 * models.GRAVITY * 0.5), m


def roll_up(variant: str, n_el: int, turns: float = 2.0) -> tuple[StaticResult, np.ndarray, np.ndarray]:
    """End moment turns 2 pi EI / L on the cantilever of H = 0.1, nu = 0.3 (initial load step 0.05): the
    result, the tip and the midpoint."""
    H = 0.1
    m, asm, loads = clamped(variant, n_el, H, nu=0.3)
    loads.add_moment(m.end_node, turns * 2 * np.pi * E * WIDTH * H**3 / 12 / L)
    result = solve_static(asm, loads, StaticSettings(initial_step=0.05), length_scale=L)
    nodes = m.node_values(result.e)
    return result, nodes[m.end_node, 0, :2], nodes[m.end_node // 2, 0, :2]


def tip_ratio(variant: str, options: dict, nu: float, n_el: int, height: float = 0.02) -> float:
    """Small tip load; tip deflection over the plane-stress Euler-Bernoulli P L^3 / (3 E I). Clamp: every
    nodal vector of node 0 (beam3243: r, r_y, r_z; its r_x free). ``options`` may name the material law
    (key "law")."""
    opts = dict(options)
    el = ElementType(variant, opts, law=opts.pop("law", None))
    dim = el.dim
    m, asm = models.cantilever(el, n_el, L, Material(E, nu, 0.0), Section("rectangle", height, WIDTH),
                               vectors=("r", "r_y", "r_z") if variant == "beam3243" else None)
    inertia = WIDTH * height**3 / 12
    P = 1e-6 * 3 * E * inertia / L**2
    loads = LoadSet(m)
    loads.add_force(m.end_node, -P * np.eye(dim)[1])
    r = solve_static(asm, loads, StaticSettings(initial_step=1.0, max_step=1.0), length_scale=L)
    assert r.converged, r.message
    return -m.node_values(r.e)[m.end_node, 0, 1] / (P * L**3 / (3 * E * inertia))


NU = 0.49
PLANE_STRAIN_EB = 1 - NU**2  # Euler-Bernoulli with E / (1 - nu^2), over the plane-stress one


def free_flight(steps: int, h: float = 1e-3, n_el: int = 4, rho_inf: float = 1.0,
                every: int = 10) -> tuple[DynamicResult, np.ndarray]:
    """Spinning (3 rad/s about the midpoint) and translating cable2d, no gravity (scenes/free_flight.toml);
    compiled stepper, modified Newton. Returns the result and the relative total-energy history."""
    m = straight_line(ElementType("cable2d"), [0.0, 0.0], [1.0, 0.0], n_el, Material(2e8, 0.0, 7850.0),
                      Section("rectangle", 0.01, 0.01))
    asm = Assembly(m, np.zeros(m.n_dof, bool))
    M = asm.mass_matrix()
    nodes = m.nodes
    v = np.zeros_like(nodes)
    rel = nodes[:, 0, :] - [0.5, 0.0]
    v[:, 0, :] = np.array([0.3, -0.2]) + 3.0 * np.stack([-rel[:, 1], rel[:, 0]], axis=1)
    v[:, 1, :] = 3.0 * np.stack([-nodes[:, 1, 1], nodes[:, 1, 0]], axis=1)
    energies: list[float] = []

    def record(st: State, info: StepInfo) -> None:
        energies.append(0.5 * st.v @ (M @ st.v) + asm.strain_energy(st.q))

    r = integrate(asm, None, None, DynamicSettings(t_end=steps * h, h=h, rho_inf=rho_inf, newton="modified"),
                  v0=v.ravel(), record=record, every=every)
    energy = np.array(energies)
    return r, energy / energy[0] - 1


def tolerance_cantilever(tol: float, n_el: int = 16,
                         residual: float | None = None) -> tuple[StaticResult, np.ndarray, np.ndarray, tuple]:
    """P L^2/EI = 5 cable2d cantilever (L/H = 20) with rtol_increment = tol (and rtol_residual = residual)."""
    m, asm, loads = clamped("cable2d", n_el, 0.1)
    EI, EA = E * WIDTH * 0.1**3 / 12, E * WIDTH * 0.1
    loads.add_force(n_el, [0.0, -5 * EI / L**2])
    settings = StaticSettings(rtol_increment=tol, rtol_residual=residual or 1e-10)
    result = solve_static(asm, loads, settings, length_scale=L)
    ref = np.array(cantilever_tip(L, EI, EA, 0.0, -5 * EI / L**2))
    return result, m.node_values(result.e)[n_el, 0], ref, (asm, loads)


# ---- the report ----------------------------------------------------------------------------------------------
OUTPUT = DOCS / "hard_cases.md"
ROW = "| {} |"


def row(*cells) -> str:
    """One Markdown table row."""
    return ROW.format(" | ".join(str(c) for c in cells))


def timed(f, *a, **k):
    """(f(*a, **k), its wall seconds)."""
    t = time.perf_counter()
    out = f(*a, **k)
    return out, time.perf_counter() - t


def short(message: str, n: int = 160) -> str:
    """The message cut after n characters."""
    return (message[:n] + " ...") if len(message) > n else message


def main(argv: list[str] | None = None) -> int:
    """``ancfgen bench hard_cases``: writes docs/benchmarks/hard_cases.md."""
    args = report_parser("hard cases", repeats=1).parse_args(argv)  # one run per case (times are indicative)
    out = ["# Hard cases", "", (f"Generated by `ancfgen bench hard_cases` ({platform.machine()}, Python "
           f"{platform.python_version()}, numpy {np.__version__}); wall times from this run, one core shared with "
           "other work (indicative). Tests: `tests/test_hard_cases.py`."), ""]

    out += ["## 1. Slenderness: cantilever P L^2/EI = 3, 256 elements", "",
            ("Reference: extensible elastica (solve_bvp, ancfgen/study/elastica.py), with the shear stiffness for "
            "beam2d_svq (k = 5/6) and beam2d_full (k = 1, plane sections; remedy 'centerline', nu = 0). "
            "floor / rtol|F|: the residual's round-off floor 100 eps | |K| |e| | over rtol_residual |F| at the "
            "solution (> 1: Newton could not converge without the floor)."), "",
            row("variant", "L/H", "converged", "iterations", "load steps", "rejected", "wall s", "tip error / L",
                "floor / rtol|F|", "message"), row(*["---"] * 10)]
    for variant in ("cable2d", "beam2d_svq", "beam2d_full"):
        for slenderness in (1e2, 1e3, 1e4):
            (error, r, (_m, asm, loads)), sec = timed(slender_cantilever, variant, slenderness)
            floor, rel = roundoff_floor_and_tolerance(asm, loads, r.e)
            out.append(row(variant, f"{slenderness:.0e}", r.converged, r.newton_iterations, len(r.steps),
                           r.rejected_steps, f"{sec:.2f}", f"{error:.2e}", f"{floor / rel:.2g}", short(r.message)))
    out += ["", ("Dynamic: cable2d pendulum (L = 1 m, E = 2e8, rho = 7850), 256 elements, rho_inf = 1, h = 1e-3 s, "
            "0.1 s, compiled stepper. Reference: energy of the exact system (conserved), error over m g L / 2."), "",
            row("L/H", "converged", "steps", "iterations", "rejected", "wall s", "energy error", "message"),
            row(*["---"] * 8)]
    for H in (1e-2, 1e-3, 1e-4):
        (r, energy, _), sec = timed(pendulum, 256, H, 1e-3, 0.1)
        out.append(row(f"{1 / H:.0e}", r.converged, r.steps, r.newton_iterations, r.rejected_steps, f"{sec:.2f}",
                       f"{energy:.2e}", short(r.message)))

    out += ["", "## 2. Two turns of roll-up: end moment 4 pi EI / L", "",
            "Reference: the circle (tip and midpoint back at the clamp). L = 2, H = 0.1, initial load step 0.05.", "",
            row("variant", "elements", "converged", "iterations", "load steps", "wall s", "|tip| / L", "|mid| / L",
                "message"), row(*["---"] * 9)]
    for variant in ("cable2d", "geb2d", "geb2d_quadratic"):
        for n in (16, 32, 64, 128):
            (r, tip, mid), sec = timed(roll_up, variant, n)
            out.append(row(variant, n, r.converged, r.newton_iterations, len(r.steps), f"{sec:.2f}",
                           f"{np.linalg.norm(tip) / 2:.2e}", f"{np.linalg.norm(mid) / 2:.2e}", short(r.message)))

    out += ["", f"## 3. Near-incompressible nu = {NU}: tip ratio against Euler-Bernoulli (plane stress E)", "",
            (f"L/H = 100, small tip load. Plane-strain Euler-Bernoulli = 1 - nu^2 = {PLANE_STRAIN_EB:.4f}; locked "
            f"values in closed form: beam2d_full plane strain {PLANE_STRAIN_EB * (1 - 2 * NU) / (1 - NU) ** 2:.5f}, "
            f"plane stress {1 - NU**2:.4f} (E/(1-nu^2) instead of E), beam3243 "
            f"{(1 + NU) * (1 - 2 * NU) / (1 - NU):.5f}."), "",
            row("variant", "options", "target", "4 el", "16 el", "64 el", "verdict"), row(*["---"] * 7)]
    cases: tuple[tuple[str, dict[str, str], float, str], ...] = (
             ("beam2d_full", {"hypothesis": "plane_strain"}, PLANE_STRAIN_EB, "locks 13x"),
             ("beam2d_full", {"hypothesis": "plane_stress"}, 1.0, "locks (1 - nu^2)"),
             ("beam2d_full", {"poisson": "centerline"}, 1.0, "remedy (plane stress only)"),
             ("beam2d_full", {"law": "diagonal"}, 1.0, "remedy (drops Poisson)"),
             ("beam2d_linear", {"hypothesis": "plane_strain"}, PLANE_STRAIN_EB, "selective integration: no lock"),
             ("beam2d_linear", {"hypothesis": "plane_stress"}, 1.0, "selective integration: no lock"),
             ("beam3243", {}, 1.0, "locks 17x"),
             ("beam3243", {"law": "diagonal"}, 1.0, "remedy (drops Poisson)"))
    for variant, options, target, verdict in cases:
        ratios = [tip_ratio(variant, options, NU, n) for n in (4, 16, 64)]
        out.append(row(variant, options or "default", f"{target:.4f}", *[f"{x:.5f}" for x in ratios], verdict))

    out += ["", "## 4. Long-time energy of a free flexible beam", "",
            ("cable2d, 4 elements, spinning at 3 rad/s and translating, no gravity; compiled stepper, modified Newton, "
            "h = 1e-3 s. Reference: the exact system conserves energy. Error: E(t)/E(0) - 1."), "",
            row("rho_inf", "steps", "converged", "iterations", "wall s", "max abs error", "first-quarter mean",
                "last-quarter mean", "message"), row(*["---"] * 9)]
    for rho_inf in (1.0, 0.9):
        (r, energy), sec = timed(free_flight, 100_000, rho_inf=rho_inf, every=20)
        q = len(energy) // 4
        out.append(row(rho_inf, r.steps, r.converged, r.newton_iterations, f"{sec:.1f}",
                       f"{np.abs(energy).max():.2e}", f"{energy[:q].mean():.2e}", f"{energy[-q:].mean():.2e}",
                       short(r.message)))

    out += ["", "## 5. Time steps on the pendulum (8 elements, rho_inf = 1)", "",
            "Reference: energy conservation; error over m g L / 2 at t_end.", "",
            row("h", "t_end", "stepper", "converged", "steps", "rejected", "iterations", "wall s", "energy error",
                "finite", "message"), row(*["---"] * 11)]
    for h in (1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 3e-2, 0.1):
        t_end = min(max(20 * h, 1e-4), 1.0)
        for compiled in (True, False):
            (r, energy, _), sec = timed(pendulum, 8, 0.01, h, t_end, compiled=compiled)
            out.append(row(f"{h:g}", f"{t_end:g}", "C" if compiled else "Python", r.converged, r.steps,
                           r.rejected_steps, r.newton_iterations, f"{sec:.2f}", f"{energy:.2e}",
                           bool(np.all(np.isfinite(r.state.q))), short(r.message)))
    (r, energy, _), sec = timed(pendulum, 8, 0.01, 0.1, 1.0, max_iterations=8, h_min=0.05)
    out += ["", (f"Forced failure (h = 0.1, max_iterations = 8, h_min = 0.05): converged = {r.converged}, "
            f"kept state at t = {r.state.t:g} (finite: {bool(np.all(np.isfinite(r.state.q)))}), message: "
            f"\"{r.message}\"")]

    out += ["", "## 6. Tolerances", "", ("Static: cable2d cantilever P L^2/EI = 5, 16 elements; reference elastica "
            "(discretization error 1.3e-6 L) and the tightest run."), "",
            row("rtol_increment", "rtol_residual", "converged", "iterations", "load steps", "rejected", "wall s",
                "error / L (elastica)", "distance / L (tightest)", "message"), row(*["---"] * 10)]
    tight = tolerance_cantilever(1e-14, residual=1e-14)[1]
    for tol in (1e-16, 1e-15, 1e-14, 1e-12, 1e-10, 1e-8, 1e-6, 1e-4):
        for residual in (None, tol):
            if residual is not None and tol < 1e-14:
                continue
            (r, tip, ref, _), sec = timed(tolerance_cantilever, tol, residual=residual)
            out.append(row(f"{tol:g}", f"{residual or 1e-10:g}", r.converged, r.newton_iterations, len(r.steps),
                           r.rejected_steps, f"{sec:.2f}", f"{np.linalg.norm(tip - ref) / 2:.2e}",
                           f"{np.linalg.norm(tip - tight) / 2:.2e}", short(r.message, 400)))
    out += ["", "Dynamic: pendulum, 8 elements, h = 1e-3 s, 50 steps; distance: max |q - q(tol = 1e-14)|.", "",
            row("tol_increment", "converged", "steps", "rejected", "iterations", "wall s", "distance", "energy error",
                "message"), row(*["---"] * 9)]
    q_ref = pendulum(8, 0.01, 1e-3, 0.05, tol_increment=1e-14)[0].state.q
    for tol in (1e-16, 1e-15, 1e-14, 1e-12, 1e-10, 1e-8, 1e-6, 1e-4):
        (r, energy, _), sec = timed(pendulum, 8, 0.01, 1e-3, 0.05, tol_increment=tol)
        out.append(row(f"{tol:g}", r.converged, r.steps, r.rejected_steps, r.newton_iterations, f"{sec:.2f}",
                       f"{np.abs(r.state.q - q_ref).max():.1e}", f"{energy:.1e}", short(r.message)))
    return finish("\n".join(out) + "\n", OUTPUT, args.no_doc)


if __name__ == "__main__":
    sys.exit(main())
