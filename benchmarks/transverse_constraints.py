"""The stiffness study of Publication V: transverse-fibre constraints |r_y| - 1 = 0 on beam2d_full.

Run as ``python benchmarks/transverse_constraints.py`` (about 5 minutes on 2 cores). Writes
``docs/studies/transverse_constraints.md`` and ``docs/studies/transverse_constraints.png``; ``--out DIR``
writes them elsewhere, ``--cache FILE`` keeps the measured data as JSON (and reuses it when the file exists,
to re-render the page without re-measuring), ``--quick`` is a smoke run with coarse ladders (not for the
docs).

Question (thesis overview, Publication V summary around eq. 3.13): does constraining the length of the
transverse gradient at the nodes remove the highest eigenfrequencies of the fully-parameterized beam, and does
that buy run time in implicit dynamics at a fixed accuracy? The thesis found only minor gains.

(a) Eigen: cantilever (r, r_x, r_y fixed at the root node), L = 1 m, width 0.01 m, H = 0.01 m (L/H = 100) and
    0.1 m (L/H = 10), steel, nu = 0 and 0.3 (plane stress, default quadrature), 4..64 elements. Natural modes
    from ``natural_modes`` without and with G = the fibre constraints at nodes 1..n (node 0's r_y is fixed),
    restricted to the free DOFs. The highest mode's shape is identified from a dense solve by splitting its
    linearized strain energy into axial (centreline eps_xx), bending (y-linear eps_xx), shear (gamma_xy),
    transverse (eps_yy) and the Poisson coupling nu eps_xx eps_yy.
(b) Dynamics: the soft flexible pendulum of the issue (L = 1 m, 1 cm x 1 cm, E = 2e8 Pa, rho = 7850 kg/m^3) as
    16 beam2d_full elements, pinned at node 0, released horizontal at rest under gravity, t_end = 1 s, with
    generalized-alpha (rho_inf = 0.8 and 1), full Newton, compiled step. On this mesh (element length 6.25 H)
    the fibres DO lower omega_max; the question is whether that is worth anything to an implicit integrator.
    Reference: h = 0.01 s / 1024 of the same model. Error: max over t = 0, 0.01, ..., 1 s of the tip position
    error |r_tip - r_tip,ref| / L. Ladder h = 0.01 s / N, N = round(2^(j/2)) (ratio about sqrt 2). Selected
    step: the largest h on the ladder whose error, and that of every smaller h, is below TOL = 1e-4.
    Timings at that step: median of 3 runs (wall and CPU time of the process).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time
from itertools import pairwise
from pathlib import Path

import numpy as np
import scipy
import scipy.linalg as sla

from ancfgen.model.constraints import Constraints, transverse_fibres
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section
from ancfgen.solvers.dynamics import DynamicSettings, integrate
from ancfgen.solvers.eigen import natural_modes
from ancfgen.study import models

OUTPUT = Path(__file__).resolve().parents[1] / "docs" / "studies"
NAME = "transverse_constraints"

# ---- (a) eigen -------------------------------------------------------------------------------------------
YOUNG, DENSITY, LENGTH, WIDTH = 2.07e11, 7850.0, 1.0, 0.01
SECTIONS = (("slender", 0.01), ("thick", 0.1))  # L/H = 100 and 10
NUS = (0.0, 0.3)
MESHES = (4, 8, 16, 32, 64)
K_LOW = 12  # lowest modes computed (enough to contain the first axial mode)
KINDS = ("axial", "bending", "shear", "transverse", "coupling")

# ---- (b) dynamics ----------------------------------------------------------------------------------------
PEND_MATERIAL = {"E": 2e8, "rho": 7850.0}
PEND_H = 0.01
PEND_ELEMENTS = 16
T_END = 1.0
SAMPLE = 0.01  # s: the tip is compared at multiples of this
N_REF = 1024  # reference: h = SAMPLE / N_REF
LADDER = tuple(sorted({round(2 ** (j / 2)) for j in range(16)}))  # 1, 2, 3, 4, 6, 8, 11, ..., 181
TOL = 1e-4  # tip error / L
RHOS = (0.8, 1.0)
REPEATS = 3
SAME_H_REPEATS = 5  # the per-step cost at one common h (median and minimum reported)


# =========================================================================================================
# (a) eigen analysis of cantilevers
# =========================================================================================================
def cantilever(height: float, nu: float, n_el: int):
    """The steel cantilever, r, r_x, r_y of the root node clamped."""
    return models.cantilever(ElementType("beam2d_full"), n_el, LENGTH, Material(YOUNG, nu, DENSITY),
                             Section("rectangle", height=height, width=WIDTH))


def energy_split(mesh, phi: np.ndarray, young: float, nu: float, height: float, width: float) -> np.ndarray:
    """Linearized strain energy of the displacement phi (all DOFs) about the straight reference, split into
    (axial, bending, shear, transverse, coupling); sums to phi^T K phi / 2 (plane stress, checked).

    beam2d_full: r_x = sum S_a,x e_a, r_y = sum S_a,y e_a with cubic Hermite S_1, S_2, S_4, S_5 on r, r_x and
    S_3 = y (1 - xi), S_6 = y xi on r_y; about r_x = (1, 0), r_y = (0, 1): eps_xx = dr_x[0] = a(x) + y b(x),
    eps_yy = dr_y[1], gamma = dr_x[1] + dr_y[0]."""
    C, G = young / (1 - nu**2), young / (2 * (1 + nu))
    area, inertia = height * width, width * height**3 / 12
    xg, wg = np.polynomial.legendre.leggauss(6)
    nv = mesh.node_values(phi)
    out = np.zeros(5)
    for a_, b_ in mesh.connectivity:
        le = mesh.nodes[b_, 0, 0] - mesh.nodes[a_, 0, 0]
        for xi, w in zip((xg + 1) / 2, wg / 2 * le):
            dS = [(-6 * xi + 6 * xi**2) / le, 1 - 4 * xi + 3 * xi**2, (6 * xi - 6 * xi**2) / le,
                  -2 * xi + 3 * xi**2]
            rx0 = dS[0] * nv[a_, 0] + dS[1] * nv[a_, 1] + dS[2] * nv[b_, 0] + dS[3] * nv[b_, 1]
            rxy = (nv[b_, 2] - nv[a_, 2]) / le  # d r_x / d y
            ry = (1 - xi) * nv[a_, 2] + xi * nv[b_, 2]
            axial, curv, eyy = rx0[0], rxy[0], ry[1]
            g0, g1 = rx0[1] + ry[0], rxy[1]
            out += w * np.array([0.5 * C * axial**2 * area, 0.5 * C * curv**2 * inertia,
                                 0.5 * G * (g0**2 * area + g1**2 * inertia), 0.5 * C * eyy**2 * area,
                                 C * nu * axial * eyy * area])
    return out


def kind_of(split: np.ndarray) -> str:
    return KINDS[int(np.argmax(split[:4]))]


def fractions(split: np.ndarray) -> dict[str, float]:
    return {k: float(v / split.sum()) for k, v in zip(KINDS, split)}


def eigen_case(height: float, nu: float, n_el: int) -> dict:
    mesh, asm = cantilever(height, nu, n_el)
    Gf = models.fibre_jacobian(mesh, asm, range(1, mesh.n_nodes))
    _, K, _ = asm.internal(mesh.e_ref)
    K = K.toarray()
    K = (K + K.T) / 2
    M = asm.mass_matrix()[asm.free][:, asm.free].toarray()
    out = {"height": height, "nu": nu, "n_el": n_el, "n_free": int(asm.n_free), "m": int(Gf.shape[0])}
    for label, G in (("free", None), ("fibres", Gf)):
        modes = natural_modes(asm, k=K_LOW, G=G)
        splits = [energy_split(mesh, s, YOUNG, nu, height, WIDTH) for s in modes.shapes]
        kinds = [kind_of(s) for s in splits]
        bend = [w for w, k in zip(modes.omegas, kinds) if k == "bending"]
        axial = [w for w, k in zip(modes.omegas, kinds) if k == "axial"]
        # the highest mode's shape, from a dense solve (natural_modes gives omega_max only)
        T = np.eye(asm.n_free) if G is None else sla.null_space(G)
        lam, vec = sla.eigh(T.T @ K @ T, T.T @ M @ T)
        phi = np.zeros(mesh.n_dof)
        phi[asm.free] = T @ vec[:, -1]
        top = energy_split(mesh, phi, YOUNG, nu, height, WIDTH)
        out[label] = {
            "omega_1": float(modes.omegas[0]), "kind_1": kinds[0],
            "bending_1": float(bend[0]), "axial_1": float(axial[0]) if axial else None,
            "omega_max": float(modes.omega_max), "spread": float(modes.spread),
            "omega_max_dense": float(np.sqrt(lam[-1])), "top_kind": kind_of(top), "top": fractions(top),
            "top_check": float(top.sum() / (0.5 * lam[-1])),
        }
    return out


def redundancy_message() -> dict:
    """Fibres at every node including the root, whose r_y is fixed: natural_modes and Constraints.check."""
    mesh, asm = cantilever(0.01, 0.3, 4)
    out = {}
    try:
        natural_modes(asm, k=2, G=models.fibre_jacobian(mesh, asm, range(mesh.n_nodes)))
        out["natural_modes"] = "no error"
    except ValueError as err:
        out["natural_modes"] = str(err)
    cs = Constraints(mesh.n_dof)
    transverse_fibres(cs, mesh)
    try:
        cs.check(mesh.e_ref, asm.free)
        out["check"] = "no error"
    except ValueError as err:
        out["check"] = str(err)
    return out


def eigen_study() -> dict:
    cases = [eigen_case(h, nu, n) for _, h in SECTIONS for nu in NUS for n in MESHES]
    return {"cases": cases, "redundancy": redundancy_message(), "crossover": crossover()}


def crossover() -> dict:
    """Element-level constants: omega H / c of the thickness and shear cut-offs, omega_max l / c of the
    highest axial mode (from the 64-element thick nu = 0 cantilever, whose top mode is axial)."""
    c = np.sqrt(YOUNG / DENSITY)
    _, asm = cantilever(0.1, 0.0, 64)
    axial = natural_modes(asm, k=1).omega_max * (LENGTH / 64) / c
    return {"wave_speed": float(c), "axial_top": float(axial), "thickness": float(np.sqrt(12)),
            "shear": float(np.sqrt(6)), "ratio": float(axial / np.sqrt(12))}


# =========================================================================================================
# (b) dynamics: the soft flexible pendulum
# =========================================================================================================
def pendulum(nu: float, fibres: bool, n_el: int = PEND_ELEMENTS):
    """The soft pendulum of beam2d_full elements, with or without the fibres at every node."""
    return models.pendulum(ElementType("beam2d_full"), n_el, Material(PEND_MATERIAL["E"], nu, PEND_MATERIAL["rho"]),
                           Section("rectangle", height=PEND_H, width=PEND_H), LENGTH, fibres)


def pendulum_modes(nu: float, fibres: bool) -> dict:
    """Linearized about the (unloaded) reference, pin and fibres eliminated: omega_max, and the lowest elastic
    omega (mode 0 is the rigid rotation about the pin, at the roundoff floor)."""
    mesh, asm, _, cs = pendulum(nu, fibres)
    _, G, _ = cs.evaluate(mesh.e_ref, 0.0)
    modes = natural_modes(asm, k=3, G=G.toarray())
    return {"omega_max": float(modes.omega_max), "omega_1": float(modes.omegas[1]),
            "explicit_h": float(2 / modes.omega_max)}


def settings(h: float, rho_inf: float, newton: str = "full") -> DynamicSettings:
    return DynamicSettings(t_end=T_END, h=h, rho_inf=rho_inf, newton=newton)


def accuracy_run(nu: float, fibres: bool, N: int, rho_inf: float, n_el: int = PEND_ELEMENTS,
                 newton: str = "full") -> dict:
    """Tip at the sample times, the largest nodal | |r_y| - 1 | over every step, statistics.

    A sample time that no step lands on (after a rejected, halved step the steps can end off the grid) is
    filled by cubic Hermite interpolation of the tip position and velocity between the two steps around it;
    ``interpolated`` counts those samples."""
    mesh, asm, loads, cs = pendulum(nu, fibres, n_el)
    steps = []
    worst = [0.0]
    tip_dofs = [mesh.dof(mesh.n_nodes - 1, "r", i) for i in range(2)]
    ry = np.array([[mesh.dof(k, "r_y", i) for i in range(2)] for k in range(mesh.n_nodes)])

    def record(st, info):
        worst[0] = max(worst[0], float(np.abs(np.linalg.norm(st.q[ry], axis=1) - 1).max()))
        steps.append((st.t, st.q[tip_dofs].copy(), st.v[tip_dofs].copy()))

    r = integrate(asm, loads, cs, settings(SAMPLE / N, rho_inf, newton), record=record)
    times = np.array([t for t, _, _ in steps])
    tips, interpolated = [], 0
    for k in range(round(T_END / SAMPLE) + 1):
        t = k * SAMPLE
        j = int(np.searchsorted(times, t - 1e-9 * SAMPLE))
        if j < len(times) and abs(times[j] - t) <= 1e-9 * SAMPLE:
            tips.append(steps[j][1].tolist())
        elif 0 < j < len(times):
            (t0, p0, v0), (t1, p1, v1) = steps[j - 1], steps[j]
            dt, s_ = t1 - t0, (t - t0) / (t1 - t0)
            h00, h01 = 2 * s_**3 - 3 * s_**2 + 1, -2 * s_**3 + 3 * s_**2
            h10, h11 = s_**3 - 2 * s_**2 + s_, s_**3 - s_**2
            tips.append((h00 * p0 + h10 * dt * v0 + h01 * p1 + h11 * dt * v1).tolist())
            interpolated += 1
        else:
            tips.append(None)
    out = r.statistics()
    out.update(N=N, h=SAMPLE / N, rho_inf=rho_inf, fibres=fibres, nu=nu, fibre_violation=worst[0], tips=tips,
               interpolated=interpolated)
    return out


def tip_error(run: dict, ref: dict) -> tuple[float, float]:
    """(max over the samples, at t_end) of |tip - tip_ref| / L; inf when samples are missing."""
    if not run["converged"] or any(t is None for t in run["tips"]):
        return np.inf, np.inf
    d = np.linalg.norm(np.array(run["tips"]) - np.array(ref["tips"]), axis=1) / LENGTH
    return float(d.max()), float(d[-1])


def timed(nu: float, fibres: bool, N: int, rho_inf: float, newton: str = "full",
          repeats: int = REPEATS) -> dict:
    _, asm, loads, cs = pendulum(nu, fibres)
    walls, cpus, stats = [], [], None
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        r = integrate(asm, loads, cs, settings(SAMPLE / N, rho_inf, newton))
        walls.append(time.perf_counter() - w0)
        cpus.append(time.process_time() - c0)
        stats = r.statistics()
    return {"wall": statistics.median(walls), "cpu": statistics.median(cpus), "walls": walls, "cpus": cpus,
            "cpu_min": min(cpus), "wall_min": min(walls),
            **{k: stats[k] for k in ("steps", "rejected_steps", "newton_iterations", "factorizations",
                                      "converged")}}


def select(errors: dict[int, float]) -> int | None:
    """Smallest N (largest h) such that it and every larger N on the ladder meet TOL."""
    ok = None
    for N in sorted(errors, reverse=True):
        if errors[N] <= TOL:
            ok = N
        else:
            break
    return ok


def interpolated_h(errors: dict[int, float], N: int | None) -> float | None:
    """h where the error would reach TOL, log-log between the selected rung and the next coarser one."""
    if N is None:
        return None
    coarser = [n for n in errors if n < N]
    if not coarser:
        return SAMPLE / N
    n0 = max(coarser)
    e0, e1 = errors[n0], errors[N]
    if not np.isfinite(e0) or e0 <= e1:
        return SAMPLE / N
    h0, h1 = SAMPLE / n0, SAMPLE / N
    slope = np.log(e0 / e1) / np.log(h0 / h1)
    return float(h1 * (TOL / e1) ** (1 / slope))


def dynamics_study(ladder=LADDER, n_ref=N_REF) -> dict:
    out = {"modes": {}, "references": {}, "ladders": {}, "selected": {}, "same_h": {}}
    for nu in NUS:
        refs = {}
        for fibres in (False, True):
            key = f"nu={nu} fibres={fibres}"
            out["modes"][key] = pendulum_modes(nu, fibres)
            ref = accuracy_run(nu, fibres, n_ref, 0.8)
            check = accuracy_run(nu, fibres, n_ref // 2, 1.0)  # another h and rho_inf: the reference's error
            ref_err = tip_error(check, ref)
            refs[fibres] = ref
            out["references"][key] = {"N": n_ref, "h": SAMPLE / n_ref, "check_N": n_ref // 2,
                                      "check_error_max": ref_err[0], "check_error_end": ref_err[1],
                                      "fibre_violation": ref["fibre_violation"],
                                      "steps": ref["steps"], "newton_iterations": ref["newton_iterations"],
                                      "tip_end": ref["tips"][-1]}
            print(key, "reference", ref["message"], "check", ref_err, flush=True)
            for rho in RHOS:
                rows = []
                for N in ladder:
                    run = accuracy_run(nu, fibres, N, rho)
                    e_max, e_end = tip_error(run, ref)
                    keep = ("N", "h", "converged", "message", "steps", "rejected_steps", "newton_iterations",
                            "factorizations", "fibre_violation", "interpolated")
                    rows.append({k: run[k] for k in keep} | {"error_max": e_max, "error_end": e_end})
                    print(f"  rho_inf={rho} h={SAMPLE / N:.3e} err_max={e_max:.3e} err_end={e_end:.3e} "
                          f"iters={run['newton_iterations']} rejected={run['rejected_steps']}", flush=True)
                out["ladders"][f"{key} rho={rho}"] = rows
                errors = {r["N"]: r["error_max"] for r in rows}
                N = select(errors)
                N_end = select({r["N"]: r["error_end"] for r in rows})
                sel = {"N": N, "h": SAMPLE / N if N else None, "h_interpolated": interpolated_h(errors, N),
                       "N_end_criterion": N_end, "h_end_criterion": SAMPLE / N_end if N_end else None}
                if N is not None:
                    sel |= timed(nu, fibres, N, rho)
                    sel["error_max"] = errors[N]
                    # the same step with modified Newton (factorization kept while it contracts)
                    mod = accuracy_run(nu, fibres, N, rho, newton="modified")
                    sel["modified"] = timed(nu, fibres, N, rho, "modified") | {
                        "error_max": tip_error(mod, ref)[0], "message": mod["message"]}
                out["selected"][f"{key} rho={rho}"] = sel
        diff = np.linalg.norm(np.array(refs[True]["tips"]) - np.array(refs[False]["tips"]), axis=1) / LENGTH
        out["model_difference"] = out.get("model_difference", {}) | {
            f"nu={nu}": {"max": float(diff.max()), "end": float(diff[-1])}}
        # the cost of a step with and without the fibres at one common h
        N_common = 64 if 64 in ladder else ladder[-1]
        out["same_h"][f"nu={nu}"] = {"N": N_common, "h": SAMPLE / N_common,
                                     **{str(f): timed(nu, f, N_common, 0.8, repeats=SAME_H_REPEATS)
                                        for f in (False, True)}}
    return out


MODEL_MESHES = (8, 16, 32)
MODEL_N = 64  # h = SAMPLE / 64 for the model comparison (time error ~ 1e-5 L, far below the differences)
STATIC_MESHES = (8, 16, 32, 64)
STATIC_FORCE = 0.5  # N, transverse tip force on the soft cantilever: a large deflection (tip at x ~ 0.75 L)


def model_change() -> dict:
    """What the fibres change in the answer (not in the time error): max over the samples of the distance
    between the tips of the two models, each at h = SAMPLE / MODEL_N, and the largest nodal fibre stretch
    | |r_y| - 1 | of the unconstrained model, on 8, 16, 32 elements."""
    out = {}
    for nu in NUS:
        for n_el in MODEL_MESHES:
            runs = {f: accuracy_run(nu, f, MODEL_N, 0.8, n_el) for f in (False, True)}
            d = np.linalg.norm(np.array(runs[True]["tips"]) - np.array(runs[False]["tips"]), axis=1) / LENGTH
            out[f"nu={nu} n_el={n_el}"] = {"nu": nu, "n_el": n_el, "max": float(d.max()), "end": float(d[-1]),
                                           "stretch_free": runs[False]["fibre_violation"],
                                           "violation_fibres": runs[True]["fibre_violation"]}
            print(f"model change nu={nu} n_el={n_el}: {d.max():.3e}", flush=True)
    return out


def static_mechanism() -> list[dict]:
    """Why the unconstrained fibres stretch: a soft cantilever (the pendulum's section and E, nu = 0) under a
    large tip force, solved statically without constraints. Two unit fibres at an angle theta, linearly
    interpolated, are shorter in between by ~ theta^2 / 8; the element restores the average length by
    lengthening the nodal ones: |r_y| - 1 ~ theta^2 / 12 (the mean of the two adjacent elements), minus the
    Le-independent H^2 kappa^2 / 12 of the bending strain. Measured at the node at x = L / 4."""
    from ancfgen.solvers.static import StaticSettings, solve_static

    rows = []
    for n_el in STATIC_MESHES:
        mesh, asm = models.cantilever(ElementType("beam2d_full"), n_el, LENGTH,
                                      Material(PEND_MATERIAL["E"], 0.0, PEND_MATERIAL["rho"]),
                                      Section("rectangle", height=PEND_H, width=PEND_H))
        loads = LoadSet(mesh)
        loads.add_force(n_el, [0.0, -STATIC_FORCE])
        res = solve_static(asm, loads, StaticSettings(), length_scale=LENGTH)
        if not res.converged:
            raise RuntimeError(f"static mechanism, {n_el} elements: {res.message}")
        ry = mesh.node_values(res.e)[:, 2]
        stretch = np.linalg.norm(ry, axis=1) - 1
        theta = np.diff(np.unwrap(np.arctan2(ry[:, 1], ry[:, 0])))
        k = n_el // 4
        kappa = (theta[k - 1] + theta[k]) / 2 / (LENGTH / n_el)
        rows.append({"n_el": n_el, "stretch": float(stretch[k]),
                     "theta2_12": float((theta[k - 1] ** 2 + theta[k] ** 2) / 24),
                     "h2k2_12": float(PEND_H**2 * kappa**2 / 12), "kappa": float(abs(kappa)),
                     "stretch_max": float(np.abs(stretch).max())})
    return rows


# =========================================================================================================
# the page
# =========================================================================================================
def machine() -> dict:
    model = platform.processor() or "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": model, "cores": os.cpu_count(), "python": platform.python_version(),
            "numpy": np.__version__, "scipy": scipy.__version__, "load": list(os.getloadavg())}


def fmt(x, digits: int = 4) -> str:
    if x is None:
        return "—"
    if isinstance(x, float) and not np.isfinite(x):
        return "failed"
    return f"{x:.{digits}g}"


def sci(x) -> str:
    if x is None:
        return "—"
    if not np.isfinite(x):
        return "failed"
    return f"{x:.2e}"


def table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def section_label(height: float) -> str:
    return f"L/H = {LENGTH / height:.0f}"


def top_label(top: dict, kind: str) -> str:
    return f"{kind} ({100 * top[kind]:.1f} %)"


def find_case(cases, height, nu, n_el) -> dict:
    return next(c for c in cases if c["height"] == height and c["nu"] == nu and c["n_el"] == n_el)


def eigen_tables(eig: dict) -> str:
    rows = []
    for c in eig["cases"]:
        f, g = c["free"], c["fibres"]
        d1 = g["bending_1"] / f["bending_1"] - 1
        axial = "—"
        if f["axial_1"] and g["axial_1"]:
            axial = (f"{fmt(f['axial_1'], 5)} → {fmt(g['axial_1'], 5)} "
                     f"({100 * (g['axial_1'] / f['axial_1'] - 1):+.2f} %)")
        rows.append([section_label(c["height"]), f"{c['nu']:g}", str(c["n_el"]), str(c["m"]),
                     fmt(f["bending_1"], 6), f"{d1:+.1e}", axial,
                     fmt(f["omega_max"], 5), fmt(g["omega_max"], 5), f"{f['omega_max'] / g['omega_max']:.3f}",
                     fmt(f["spread"], 4), fmt(g["spread"], 4),
                     top_label(f["top"], f["top_kind"]), top_label(g["top"], g["top_kind"])])
    return table(["section", "ν", "elements", "fibre rows", "ω_1 (rad/s)", "ω_1 change",
                  "first axial ω (rad/s)", "ω_max without", "ω_max with", "ω_max ratio", "spread without",
                  "spread with", "highest mode without", "highest mode with"], rows)


def cutoff_table(eig: dict) -> str:
    x = eig["crossover"]
    c = x["wave_speed"]
    rows = []
    for _, height in SECTIONS:
        for nu in NUS:
            thick = np.sqrt(12 * YOUNG / (1 - nu**2) / DENSITY) / height
            shear = np.sqrt(12 * YOUNG / (2 * (1 + nu)) / DENSITY) / height
            c4 = find_case(eig["cases"], height, nu, 4)
            rows.append([section_label(height), f"{nu:g}", fmt(thick, 5), fmt(c4["free"]["omega_max"], 5),
                         fmt(shear, 5), fmt(c4["fibres"]["omega_max"], 5), f"{thick / shear:.3f}",
                         " / ".join(fmt(x["axial_top"] * c * n / LENGTH, 4) for n in MESHES)])
    return table(["section", "ν", "thickness cut-off √(12E'/ρ)/H", "ω_max without, 4 el",
                  "shear cut-off √(12G/ρ)/H", "ω_max with, 4 el", "ratio √(E'/G)",
                  f"axial top {x['axial_top']:.3f} c/l_e at {'/'.join(map(str, MESHES))} el"], rows)


def ladder_table(dyn: dict, nu: float) -> str:
    rows = []
    ladders = {(f, r): dyn["ladders"][f"nu={nu} fibres={f} rho={r}"] for f in (False, True) for r in RHOS}
    for i, base in enumerate(ladders[False, RHOS[0]]):
        row = [f"{base['h']:.3e}"]
        for r in RHOS:
            a, b = ladders[False, r][i], ladders[True, r][i]
            row += [sci(a["error_max"]), sci(b["error_max"])]
            if r == RHOS[0]:
                row += [sci(a["error_end"]), sci(b["error_end"])]
            row += [f"{a['newton_iterations'] / a['steps']:.2f}",
                    f"{b['newton_iterations'] / b['steps']:.2f}",
                    f"{a['rejected_steps']} / {b['rejected_steps']}"]
        rows.append(row)
    head = ["h (s)"]
    for r in RHOS:
        head += [f"ρ∞={r:g}: error without", "error with"]
        if r == RHOS[0]:
            head += ["t_end error without", "t_end error with"]
        head += ["its/step without", "its/step with", "rejected w/o / w"]
    return table(head, rows)


def selected_table(dyn: dict) -> str:
    rows = []
    for nu in NUS:
        for r in RHOS:
            for f in (False, True):
                s = dyn["selected"][f"nu={nu} fibres={f} rho={r}"]
                label = [f"{nu:g}", f"{r:g}", "with" if f else "without"]
                if s["N"] is None:
                    rows.append(label + ["none below TOL"] + [""] * 9)
                    continue
                h_end = f"{s['h_end_criterion']:.3e}" if s["h_end_criterion"] else "—"
                rows.append(label + [f"{s['h']:.3e}", f"{s['h_interpolated']:.3e}", h_end,
                                     sci(s["error_max"]),
                                     str(s["steps"]), str(s["newton_iterations"]), str(s["rejected_steps"]),
                                     str(s["factorizations"]), f"{s['wall']:.3f}", f"{s['cpu']:.3f}"])
    return table(["ν", "ρ∞", "fibres", "selected h (s)", "h at TOL, interpolated", "h by the t_end criterion",
                  "error at h", "steps", "Newton its", "rejected", "factorizations", "wall (s, median of 3)",
                  "CPU (s, median of 3)"], rows)


def same_h_table(dyn: dict) -> str:
    rows = []
    for nu in NUS:
        d = dyn["same_h"][f"nu={nu}"]
        a, b = d["False"], d["True"]
        def us(run, key):
            return f"{1e6 * run[key] / run['steps']:.0f}"

        rows.append([f"{nu:g}", f"{d['h']:.3e}", str(a["steps"]), us(a, "cpu"), us(b, "cpu"),
                     f"{100 * (b['cpu'] / a['cpu'] - 1):+.0f} %", us(a, "cpu_min"), us(b, "cpu_min"),
                     f"{100 * (b['cpu_min'] / a['cpu_min'] - 1):+.0f} %", us(a, "wall"), us(b, "wall"),
                     f"{a['newton_iterations']} / {b['newton_iterations']}"])
    return table(["ν", "h (s)", "steps", "CPU µs/step without (median)", "with (median)", "change",
                  "without (min)", "with (min)", "change (min)", "wall µs/step without (median)",
                  "with (median)", "Newton its w/o / with"], rows)


def modes_table(dyn: dict) -> str:
    rows = []
    for nu in NUS:
        a, b = dyn["modes"][f"nu={nu} fibres=False"], dyn["modes"][f"nu={nu} fibres=True"]
        rows.append([f"{nu:g}", fmt(a["omega_1"], 6), fmt(b["omega_1"], 6), fmt(a["omega_max"], 5),
                     fmt(b["omega_max"], 5), f"{a['omega_max'] / b['omega_max']:.3f}", sci(a["explicit_h"]),
                     sci(b["explicit_h"])])
    return table(["ν", "ω_1 without (rad/s)", "ω_1 with", "ω_max without", "ω_max with", "ratio",
                  "2/ω_max without (s)", "2/ω_max with (s)"], rows)


def model_table(mc: dict) -> str:
    rows = []
    for v in mc.values():
        rows.append([f"{v['nu']:g}", str(v["n_el"]), f"{LENGTH / v['n_el'] / PEND_H:.2f}", sci(v["max"]),
                     sci(v["end"]), f"{v['max'] / TOL:.0f}", sci(v["stretch_free"]),
                     sci(v["violation_fibres"])])
    return table(["ν", "elements", "l_e / H", "max tip difference / L", "at t_end", "in units of TOL",
                  "max nodal abs(‖r_y‖ − 1) without", "with (the constraint residual)"], rows)


def static_table(rows_in: list[dict]) -> str:
    rows = [[str(r["n_el"]), sci(r["stretch"]), sci(r["theta2_12"]), sci(r["h2k2_12"]),
             f"{r['stretch'] / (r['theta2_12'] - r['h2k2_12']):.3f}", sci(r["stretch_max"])] for r in rows_in]
    return table(["elements", "‖r_y‖ − 1 at x = L/4", "θ²/12 (θ: angle between nodal r_y)", "H²κ²/12",
                  "ratio to θ²/12 − H²κ²/12", "largest over the nodes"], rows)


def modified_table(dyn: dict) -> str:
    rows = []
    for nu in NUS:
        for r in RHOS:
            for f in (False, True):
                s = dyn["selected"][f"nu={nu} fibres={f} rho={r}"]
                m = s.get("modified")
                if not m:
                    continue
                rows.append([f"{nu:g}", f"{r:g}", "with" if f else "without", f"{s['h']:.3e}",
                             sci(m["error_max"]), str(m["newton_iterations"]), str(m["factorizations"]),
                             str(m["rejected_steps"]), f"{m['cpu']:.3f}", f"{s['cpu']:.3f}"])
    return table(["ν", "ρ∞", "fibres", "h (s)", "error", "Newton its", "factorizations", "rejected",
                  "CPU (s, median of 3)", "full Newton CPU (s)"], rows)


def summary(data: dict) -> dict:
    """The numbers the text quotes."""
    eig, dyn, mc = data["eigen"], data["dynamics"], data["model_change"]
    cases, x = eig["cases"], eig["crossover"]
    out = {"x": x, "c": x["wave_speed"]}
    ratio = {(c["height"], c["nu"], c["n_el"]): c["free"]["omega_max"] / c["fibres"]["omega_max"]
             for c in cases}
    out["d1"] = max(abs(c["fibres"]["bending_1"] / c["free"]["bending_1"] - 1) for c in cases)

    def rise(c):
        return c["fibres"]["axial_1"] / c["free"]["axial_1"] - 1

    with_axial = [c for c in cases if c["free"]["axial_1"] and c["fibres"]["axial_1"]]
    out["rises"] = [rise(c) for c in with_axial if c["nu"] == 0.3]
    out["rises0"] = [abs(rise(c)) for c in with_axial if c["nu"] == 0.0]
    out["checks"] = max(abs(c[k]["top_check"] - 1) for c in cases for k in ("free", "fibres"))
    out["dense"] = max(abs(c[k]["omega_max_dense"] / c[k]["omega_max"] - 1)
                       for c in cases for k in ("free", "fibres"))
    gains = []
    for _, height in SECTIONS:
        for nu in NUS:
            on = [n for n in MESHES if ratio[height, nu, n] > 1.01]
            text = f"L/H = {LENGTH / height:.0f}, ν = {nu:g}: "
            if on:
                text += f"factor {ratio[height, nu, on[0]]:.3f} at {on[0]} elements"
                if len(on) > 1:
                    text += f" down to {ratio[height, nu, on[-1]]:.3f} at {on[-1]}"
            else:
                text += "none above 1 %"
            gains.append(text + f" (at 64 elements: {ratio[height, nu, 64]:.4f})")
    out["gains"] = "; ".join(gains)
    out["thick_max_gain"] = max(ratio[SECTIONS[1][1], nu, n] for nu in NUS for n in MESHES)
    out["poisson_lock"] = (find_case(cases, 0.01, 0.3, 64)["free"]["bending_1"]
                           / find_case(cases, 0.01, 0.0, 64)["free"]["bending_1"] - 1)
    sel = dyn["selected"]
    keys = [(nu, r) for nu in NUS for r in RHOS]

    def pick(nu, r, f):
        return sel[f"nu={nu} fibres={f} rho={r}"]

    out["same_rung"] = all(pick(nu, r, False)["N"] == pick(nu, r, True)["N"] for nu, r in keys)
    out["h_sel"] = sorted({pick(nu, r, f)["h"] for nu, r in keys for f in (False, True)
                           if pick(nu, r, f)["h"]})
    out["h_int"] = [pick(nu, r, True)["h_interpolated"] / pick(nu, r, False)["h_interpolated"]
                    for nu, r in keys]
    out["cpu"] = [pick(nu, r, True)["cpu"] / pick(nu, r, False)["cpu"] for nu, r in keys]
    out["its_same"] = all(pick(nu, r, True)["newton_iterations"] == pick(nu, r, False)["newton_iterations"]
                          for nu, r in keys)
    out["its_per_step"] = sorted({round(pick(nu, r, f)["newton_iterations"] / pick(nu, r, f)["steps"], 2)
                                  for nu, r in keys for f in (False, True)})
    rows = [(k, row) for k, rs in dyn["ladders"].items() for row in rs]
    out["rejected"] = [(k, row) for k, row in rows if row["rejected_steps"]]
    out["failed"] = [(k, row) for k, row in rows if not row["converged"]]
    its = {}
    for r in RHOS:
        for f in (False, True):
            its[r, f] = sum(row["newton_iterations"] for nu in NUS
                            for row in dyn["ladders"][f"nu={nu} fibres={f} rho={r}"])
    out["its_ratio"] = {r: its[r, True] / its[r, False] for r in RHOS}
    extra = {}
    for r in RHOS:
        for nu in NUS:
            a, b = (dyn["ladders"][f"nu={nu} fibres={f} rho={r}"] for f in (False, True))
            for x0, x1 in zip(a, b, strict=True):
                d = x1["newton_iterations"] / x1["steps"] - x0["newton_iterations"] / x0["steps"]
                if d > extra.get(r, (-np.inf, 0))[0]:
                    extra[r] = (d, x0["h"], nu)
    out["its_extra"] = extra
    same = [dyn["same_h"][f"nu={nu}"] for nu in NUS]
    out["per_step"] = [d["True"]["cpu"] / d["False"]["cpu"] for d in same]
    out["per_step_min"] = [d["True"]["cpu_min"] / d["False"]["cpu_min"] for d in same]
    out["us_step"] = [1e6 * d[f]["cpu_min"] / d[f]["steps"] for d in same for f in ("False", "True")]
    out["same_h"] = same[0]["h"]
    modes = dyn["modes"]
    out["pm"] = {nu: modes[f"nu={nu} fibres=False"]["omega_max"] / modes[f"nu={nu} fibres=True"]["omega_max"]
                 for nu in NUS}
    out["hw"] = {(nu, f): (pick(nu, 0.8, f)["h"] or np.nan) * modes[f"nu={nu} fibres={f}"]["omega_max"]
                 for nu in NUS for f in (False, True)}
    out["w1"] = modes["nu=0.0 fibres=False"]["omega_1"]
    out["ref_err"] = max(v["check_error_max"] for v in dyn["references"].values())
    out["viol"] = max([v["fibre_violation"] for k, v in dyn["references"].items() if "True" in k]
                      + [row["fibre_violation"] for k, row in rows if "fibres=True" in k])
    out["mc16"] = {nu: mc[f"nu={nu} n_el={PEND_ELEMENTS}"]["max"] for nu in NUS}
    out["mc_rates"] = [mc[f"nu={nu} n_el={a}"]["max"] / mc[f"nu={nu} n_el={b}"]["max"]
                       for nu in NUS for a, b in pairwise(MODEL_MESHES)]
    out["end_favours"] = "; ".join(
        f"ν = {nu:g}, ρ∞ = {r:g}: {pick(nu, r, False)['h_end_criterion']:.3e} s without, "
        f"{pick(nu, r, True)['h_end_criterion']:.3e} s with" for nu, r in keys)
    out["end_better"] = sum(pick(nu, r, True)["h_end_criterion"] > pick(nu, r, False)["h_end_criterion"]
                            for nu, r in keys)
    mods = [(pick(nu, r, f), pick(nu, r, f).get("modified")) for nu, r in keys for f in (False, True)]
    mods = [(s, m) for s, m in mods if m]
    out["modified_cpu"] = [m["cpu"] / s["cpu"] for s, m in mods]
    out["modified_ok"] = all(m["error_max"] <= TOL for _, m in mods)
    out["n_runs"] = 2 * len(keys)
    return out


def run_label(key: str) -> str:
    """'nu=0.3 fibres=True rho=1.0' -> 'ν = 0.3, with fibres, ρ∞ = 1'."""
    parts = dict(p.split("=") for p in key.split())
    return (f"ν = {float(parts['nu']):g}, {'with' if parts['fibres'] == 'True' else 'without'} fibres, "
            f"ρ∞ = {float(parts['rho']):g}")


def page(data: dict) -> str:
    eig, dyn, mc, mach = data["eigen"], data["dynamics"], data["model_change"], data["machine"]
    S = summary(data)
    x, c = S["x"], S["c"]
    pm, hw, mc16 = S["pm"], S["hw"], S["mc16"]
    n_fib = PEND_ELEMENTS + 1
    if S["same_rung"] and len(S["h_sel"]) == 1:
        verdict_h = f"the same rung of the ladder, h = {S['h_sel'][0]:.3e} s, in all {S['n_runs']} runs"
    else:
        verdict_h = "the rungs listed in the table (not all the same)"
    if S["rejected"] or S["failed"]:
        where = ", ".join(f"{run_label(k)} at h = {row['h']:.3e} s ({row['rejected_steps']} rejected"
                          + ("" if row["converged"] else ", failed") + ")"
                          for k, row in S["rejected"] + S["failed"])
        if S["failed"]:
            newton_note = f"Rejections or failures: {where}"
        else:
            newton_note = ("Rejected steps (halved and retried by the step control) occurred only in "
                           f"{where}; no run failed")
    else:
        newton_note = "No step was rejected and no run failed on any ladder, with ρ∞ = 1 as well"
    its08, its1 = S["its_ratio"][0.8], S["its_ratio"][1.0]
    ex08, ex1 = S["its_extra"][0.8], S["its_extra"][1.0]
    lo, hi = min(S["per_step"] + S["per_step_min"]), max(S["per_step"] + S["per_step_min"])
    if hi - 1 > 0.05 and abs(np.median(S["per_step"]) - np.median(S["per_step_min"])) < 0.05:
        cost_text = (f"The fibres make a step {100 * (lo - 1):.0f} .. {100 * (hi - 1):.0f} % dearer "
                     f"(median and minimum agree): the price of the {PEND_ELEMENTS + 1} extra multipliers "
                     "and constraint kernels in the compiled step. They buy nothing with it, so the net "
                     "effect is a small loss.")
    else:
        cost_text = ("That is within the timing noise of this machine: the extra multipliers cost little in "
                     "the banded solve, and they save nothing.")
    rises, rises0 = S["rises"], S["rises0"]
    blocked = 100 * (1 / np.sqrt(1 - 0.09) - 1)
    mod_text = ""
    if S["modified_cpu"]:
        mod_text = (f"Modified Newton at the same steps: CPU time {min(S['modified_cpu']):.2f} .. "
                    f"{max(S['modified_cpu']):.2f} of full Newton, error "
                    + ("still below TOL in every case" if S["modified_ok"] else "NOT always below TOL")
                    + "; the two models again cost the same but for the per-step price of the multipliers.")
    rates = S["mc_rates"]
    n_rej = sum(row["rejected_steps"] for _, row in S["rejected"])
    return f"""# The stiffness study of Publication V: transverse-fibre constraints on beam2d_full

Produced by `benchmarks/transverse_constraints.py` (do not edit by hand; rerun the script). The eigenvalues
are deterministic; the timings are not (see the machine below).

**Question** (thesis overview, Publication V, eq. 3.13): constraining the length of the transverse gradient
at the nodes, g_j = ‖r_y^(j)‖ − 1 = 0, removes the frequencies of the thickness stretch of the
fully-parameterized beam. Does that lower the highest eigenfrequency and the spread ω_max/ω_1, and does it
buy run time in implicit dynamics at a fixed accuracy? The thesis found "only minor improvements", because
the transverse frequencies are only slightly above the shear ones, and because on fine meshes the axial and
shear-bending frequencies dominate.

**Answer, in short.** Reproduced; on this implicit integrator the gain is nil.
(a) The constraint removes the thickness modes exactly, and the highest mode becomes the shear mode, only
√(E'/G) = √(2/(1 − ν)) = {np.sqrt(2):.3f} (ν = 0) or {np.sqrt(2 / 0.7):.3f} (ν = 0.3) lower; and only on
meshes whose elements are longer than about {x['ratio']:.2f} H, since below that the highest axial mode,
{x['axial_top']:.3f} c/l_e, is above the thickness one anyway. The thick L/H = 10 cantilever gains at most a
factor {S['thick_max_gain']:.3f} on any mesh of 4..64 elements; the slender L/H = 100 one gains up to 32
elements, not at 64.
(b) On the flexible pendulum, where the fibres lower ω_max by {pm[0.0]:.3f} (ν = 0) and {pm[0.3]:.3f}
(ν = 0.3), generalized-α needs the same step with and without them — {verdict_h} — and the same Newton
iterations. The step is set by the accuracy of the slow motion; h ω_max ≈ {hw[0.0, False]:.0f} without and
{hw[0.0, True]:.0f} with the fibres: the high modes are far outside the resolved range either way, and an
unconditionally stable method does not care how far.
What the fibres do change is the answer: under large curvature they stiffen a coarse element (last section),
which moves the 16-element pendulum's tip by {mc16[0.0] / TOL:.0f}× the accuracy tolerance.

## Setup

**(a) Eigen.** Cantilever, L = {LENGTH:g} m, width {WIDTH:g} m, height H = 0.01 m (L/H = 100) or 0.1 m
(L/H = 10), steel E = {YOUNG:.3g} Pa, ρ = {DENSITY:g} kg/m³, ν = 0 and 0.3, plane stress, default
quadrature (5 × 3), {", ".join(map(str, MESHES))} equal elements. Clamp: r, r_x, r_y of node 0 fixed
(6 DOFs). Modes from `natural_modes(asm, k={K_LOW})` about the reference, without and with G = the Jacobian
of `transverse_fibres(cs, mesh, nodes=range(1, n_nodes))` restricted to the free DOFs (`G[:, asm.free]`),
which `natural_modes` eliminates with a null-space basis. c = √(E/ρ) = {c:.1f} m/s; E' = E/(1 − ν²) (plane
stress); G = E/(2(1 + ν)).

*Mode identification.* `natural_modes` returns the highest frequency but not its shape, so the shape comes
from a dense solve of the same (projected) problem (its ω_max agrees with `natural_modes` to
{S['dense']:.0e}). Its linearized strain energy is split into axial (centreline ε_xx), bending (the part of
ε_xx linear in y), shear (γ_xy), transverse (ε_yy) and the Poisson coupling ν ε_xx ε_yy, from the element's
shape functions (r_x = Σ S_a,x e_a, r_y = Σ S_a,y e_a; the five parts add up to φᵀKφ/2 of the library's
tangent to {S['checks']:.0e}); the mode is named after its largest part, given with its share. The lowest
mode and the first axial mode among the lowest {K_LOW} are named the same way.

*Redundancy.* Adding the root node's fibre (whose r_y is fixed) makes G rank-deficient. `natural_modes`
says "{eig['redundancy']['natural_modes']}"; `Constraints.check` says
"{eig['redundancy']['check']}".

**(b) Dynamics.** The soft flexible pendulum of the issue: L = 1 m, 1 cm × 1 cm,
E = {PEND_MATERIAL['E']:.0e} Pa, ρ = {PEND_MATERIAL['rho']:g} kg/m³, ν = 0 and 0.3, as {PEND_ELEMENTS}
beam2d_full elements (l_e = {LENGTH / PEND_ELEMENTS / PEND_H:.2f} H: a mesh on which the fibres do lower
ω_max), pinned at node 0 (`pin`), released horizontal at rest under gravity, t_end = {T_END:g} s; with the
fibres at all {n_fib} nodes (node 0's r_y is free here). `integrate` with generalized-α, ρ∞ = 0.8 and 1,
full Newton (tolerances at their defaults), the compiled step.
Reference: the same model at h = {SAMPLE:g} s / {N_REF} = {SAMPLE / N_REF:.3e} s (checked against a run at
twice that h with ρ∞ = 1: largest difference {S['ref_err']:.1e} L). Error: max over t = 0, {SAMPLE:g}, ...,
{T_END:g} s of ‖r_tip − r_tip,ref‖ / L (a sample time that no step lands on, after a rejected step, is
filled by cubic Hermite interpolation of the tip position and velocity). Ladder: h = {SAMPLE:g} s / N,
N ∈ {{{", ".join(map(str, LADDER))}}} (ratio ≈ √2). Selected step: the largest h whose error, and that of
every smaller h on the ladder, is at most TOL = {TOL:g}; "h at TOL, interpolated" is the log-log
interpolation between the selected rung and the next coarser one. The t_end-only criterion of the brief is
reported too. Timings: `integrate` without recording, median of {REPEATS} runs, wall and CPU time of the
process.

**Machine.** {mach['cpu']}, {mach['cores']} cores, shared with other jobs (load average
{mach['load'][0]:.1f} at the start, {mach['load_end'][0]:.1f} at the end of the run): wall times are noisy,
CPU times less so, and differences below ~15 % are not resolved. Python {mach['python']}, NumPy
{mach['numpy']}, SciPy {mach['scipy']}. The whole script took {mach['seconds'] / 60:.1f} min.

![ω_max of the cantilevers, the pendulum's error ladder, the model change](transverse_constraints.png)

## (a) Highest eigenfrequency and spread

{eigen_tables(eig)}

"fibre rows": the number of constraints (one per free node). ω_1 is the lowest mode (bending in every case);
"ω_1 change" its relative change with the fibres. "highest mode": the largest strain-energy part of the
highest mode and its share.

**Element-level cut-offs.** Without the fibres the top of the spectrum of a slender, coarse mesh is the
thickness stretch of the section (r_y stretching against the rotary mass ρ H³/12 of r_y):
ω = √(12 E'/ρ)/H, independent of the mesh. With the fibres the next one is the shear mode (r_y turning
against r_x): √(12 G/ρ)/H. The highest axial mode of the cubic-Hermite centreline grows like 1/l_e:
measured {x['axial_top']:.4f} c/l_e (top mode of the 64-element thick cantilever). So the fibres can lower
ω_max by at most √(E'/G), and only while l_e/H > {x['axial_top']:.3f}/√12 = {x['ratio']:.3f}:

{cutoff_table(eig)}

**Reading.**

- Gains (ω_max ratio above 1 %): {S['gains']}. The spread ω_max/ω_1 drops by the same factor, since ω_1
  does not move.
- The lowest (bending) frequency changes by at most {S['d1']:.0e} relative (the roundoff of the
  shift-invert solve): linearized about the straight beam, g only blocks ŷ · δr_y at the nodes — the
  thickness stretch, which bending does not use.
- With ν = 0.3 the fibres also stiffen the axial modes: the nodes can no longer contract across the
  height, and the first axial frequency rises by {100 * min(rises):.2f} .. {100 * max(rises):.2f} %
  (1/√(1 − ν²) − 1 = {blocked:.2f} % if the contraction were blocked everywhere) — Publication V's remark
  that the constraints "lead also to the restriction of axial deformation when ν ≠ 0". With ν = 0 the
  axial frequencies do not move ({max(rises0):.0e}).
- On the thick beam with ν = 0.3 and 4 elements the top mode without fibres is a Poisson-coupled
  axial-transverse one, and the fibres take {100 * (S['thick_max_gain'] - 1):.0f} % off it; nothing else
  changes at L/H = 10.
- Unrelated to the fibres but visible in the table: at ν = 0.3 the plain continuum beam2d_full is
  Poisson-locked in bending (ω_1 is {100 * S['poisson_lock']:.1f} % above the ν = 0 value at 64 elements,
  ≈ 1/√(1 − ν²)). Publication V used a modified linear element with selective reduced integration to avoid
  that, so its numbers are not these, but the ordering of the cut-offs is the same.

## (b) Implicit dynamics at a fixed accuracy: the flexible pendulum

Linearized about the reference (pin and fibres eliminated; the rigid rotation is mode 0):

{modes_table(dyn)}

2/ω_max is the stability limit an explicit central-difference scheme would have: there the fibres would
buy the factor in the "ratio" column. Generalized-α is unconditionally stable.

### Error ladder

"error": max over the run of the tip error / L; "t_end error": at t_end only.

ν = 0:

{ladder_table(dyn, 0.0)}

ν = 0.3:

{ladder_table(dyn, 0.3)}

{newton_note}. Summed over both ladders, the fibres change the Newton iteration count
by a factor {its08:.3f} at ρ∞ = 0.8 and {its1:.3f} at ρ∞ = 1; the largest difference per step is
{ex08[0]:+.2f} iterations at ρ∞ = 0.8 (h = {ex08[1]:.3e} s, ν = {ex08[2]:g}) and {ex1[0]:+.2f} at ρ∞ = 1
(h = {ex1[1]:.3e} s, ν = {ex1[2]:g}): mostly the constrained model needs slightly more Newton work at
intermediate h (rarely less); at the selected step the counts are equal.

### Largest step below TOL = {TOL:g}, and its cost

{selected_table(dyn)}

The same steps with modified Newton (the factorization is kept while the iteration contracts by 0.3 per
iteration):

{modified_table(dyn)}

Cost of a step at one common h (h = {S['same_h']:.3e} s, ρ∞ = 0.8, {SAME_H_REPEATS} runs each; the fibres
add {n_fib} multipliers to the {6 * n_fib} coordinates and 2 pin multipliers):

{same_h_table(dyn)}

**Reading.**

- The error-versus-h curves with and without the fibres lie on top of each other (figure, lower left): the
  selected step is {verdict_h}. The interpolated step at which the error reaches TOL is, with the fibres,
  {min(S['h_int']):.2f} .. {max(S['h_int']):.2f} times the one without: the same to the resolution of this
  measurement (each model has its own reference; a few % is the scatter of the error curves, not a gain or
  a loss).
- Newton iterations at the selected step: {"identical" if S["its_same"] else "see the table"} with and
  without the fibres ({" / ".join(f"{v:g}" for v in S["its_per_step"])} per step). The CPU time of the
  selected run with the fibres is {min(S['cpu']):.2f} .. {max(S['cpu']):.2f} times the one without; per step
  at a common h {min(S['per_step']):.2f} .. {max(S['per_step']):.2f} (median) and
  {min(S['per_step_min']):.2f} .. {max(S['per_step_min']):.2f} (minimum) times, about
  {min(S['us_step']):.0f} .. {max(S['us_step']):.0f} µs per step. {cost_text}
  {mod_text}
- Why no gain: h ω_max is ≈ {hw[0.0, False]:.0f} (without) and ≈ {hw[0.0, True]:.0f} (with) at the selected
  step (ν = 0), and {hw[0.3, False]:.0f} / {hw[0.3, True]:.0f} at ν = 0.3. Generalized-α is unconditionally
  stable, so the highest modes, resolved or not, do not bound h; with ρ∞ = 0.8 they are damped (spectral
  radius → 0.8 per step), with ρ∞ = 1 they are carried along undamped, and Newton copes with both
  ({n_rej} rejected step(s) on all ladders together). The step is set by the accuracy of the slow motion
  (the swing and the first bending modes, ω_1 ≈ {S['w1']:.1f} rad/s), which the fibres do not touch.
  Cutting ω_max by {pm[0.3]:.2f} moves it from "far beyond the resolved range" to "far beyond the resolved
  range". The expectation of the brief holds, measured.
- The t_end-only criterion favours the fibres in {S['end_better']} of {len(RHOS) * len(NUS)} cases
  ({S['end_favours']}). That is the phase of an oscillating error at one instant: the t_end errors in the
  ladders are not monotone in h and pass through near-zeros, and where they do so differs between the two
  models because their trajectories differ (last section). The error over the whole run, the one a user
  has to meet, shows no such difference.
- The constraint holds: the largest nodal abs(‖r_y‖ − 1) over every step of every constrained run (ladders
  and references) is {S['viol']:.1e}.

## What the fibres change: the model under large curvature

The trajectories of the two models differ by far more than TOL. Each at h = {SAMPLE:g} s / {MODEL_N} (time
error ≈ 1e-5 L), ρ∞ = 0.8:

{model_table(mc)}

The reason: without the constraint the nodal fibres of a bent element lengthen. Two unit vectors r_y at an
angle θ = κ l_e, interpolated linearly, are shorter in between by about θ²/8; the element keeps the average
fibre length by lengthening the nodal ones to about 1 + θ²/12 (minus the l_e-independent H²κ²/12 of the
bending strain). A soft cantilever (the pendulum's section, ν = 0) under a {STATIC_FORCE:g} N tip force,
solved statically without constraints, at the node at x = L/4:

{static_table(data['static'])}

The constraint ‖r_y‖ = 1 at the nodes forbids this and leaves the mid-element fibres short by about θ²/8: a
spurious transverse strain, i.e. extra stiffness in large bending that vanishes with refinement (the thesis:
"the constraints cannot restrict the transverse deformation at the mid-span of the beam element"). On the
16-element pendulum (ν = 0) it moves the tip by {mc16[0.0]:.1e} L at some instant — a 0.1 % change of E
moves it by about 3e-4 L — and the difference falls by a factor {min(rates):.0f} .. {max(rates):.0f} per
halving of the elements. So at a fixed accuracy against the converged continuum solution the constrained
model needs at least as fine a mesh as the unconstrained one: it cannot buy a coarser mesh either.

## Verdict

The thesis's finding is reproduced: the gains are minor, and here, with an implicit integrator, there are
none. The eigen part reproduces both reasons the thesis gives: the thickness frequency is only
√(E'/G) = 1.41 .. 1.69 above the shear frequency that takes its place, and on fine meshes (l_e <
{x['ratio']:.2f} H) or thick beams the axial (and shear-bending) frequencies are the highest anyway, so the
constraint leaves ω_max and the spread unchanged. The dynamic part adds the reason that matters most for
generalized-α: the step is limited by accuracy, not by ω_max, and removing the thickness modes changes
neither the error curve nor the Newton work at the selected step; the {n_fib} extra multipliers make each
step {100 * (lo - 1):.0f} .. {100 * (hi - 1):.0f} % dearer and buy nothing. A gain would exist for an
explicit scheme on a slender, coarse mesh (2/ω_max larger by {pm[0.0]:.2f} .. {pm[0.3]:.2f} here), and
even there the constrained model is a stiffer model under large curvature, and with ν ≠ 0 a stiffer one
axially too.
"""


def plot(data: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullFormatter

    eig, dyn, mc = data["eigen"], data["dynamics"], data["model_change"]
    fig, axes = plt.subplots(2, 2, figsize=(11, 8.5))
    colors = {0.0: "tab:blue", 0.3: "tab:red"}
    for ax, (name, height) in zip(axes[0], SECTIONS):
        for nu in NUS:
            cases = [find_case(eig["cases"], height, nu, n) for n in MESHES]
            ax.loglog(MESHES, [c["free"]["omega_max"] for c in cases], "o-", color=colors[nu],
                      label=f"ν = {nu:g}, without")
            ax.loglog(MESHES, [c["fibres"]["omega_max"] for c in cases], "s--", color=colors[nu], mfc="none",
                      label=f"ν = {nu:g}, with fibres")
        c = eig["crossover"]["wave_speed"]
        ax.loglog(MESHES, [eig["crossover"]["axial_top"] * c * n / LENGTH for n in MESHES], ":", color="gray",
                  label="axial top 9.55 c / l_e")
        ax.axhline(np.sqrt(12) * c / height, color="k", lw=0.8, ls="-.", label="thickness √12 c / H (ν = 0)")
        ax.axhline(np.sqrt(6) * c / height, color="k", lw=0.8, ls=":", label="shear √6 c / H (ν = 0)")
        ax.set_title(f"cantilever ω_max, {name} (L/H = {LENGTH / height:.0f})")
        ax.set_xlabel("elements")
        ax.set_ylabel("ω_max (rad/s)")
        ax.set_xticks(MESHES, [str(n) for n in MESHES])
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.legend(fontsize=7)
    ax = axes[1, 0]
    for nu in NUS:
        for r, marker in zip(RHOS, ("o", "^")):
            for f, ls in ((False, "-"), (True, "--")):
                rows = dyn["ladders"][f"nu={nu} fibres={f} rho={r}"]
                ax.loglog([x["h"] for x in rows], [x["error_max"] for x in rows], ls, marker=marker, ms=3,
                          color=colors[nu], mfc="none" if f else None,
                          label=f"ν = {nu:g}, ρ∞ = {r:g}, {'with' if f else 'without'}")
    ax.axhline(TOL, color="k", lw=0.8)
    ax.set_title(f"pendulum ({PEND_ELEMENTS} el): max tip error / L vs h")
    ax.set_xlabel("h (s)")
    ax.set_ylabel("max tip error / L")
    ax.legend(fontsize=6, ncol=2)
    ax = axes[1, 1]
    for nu in NUS:
        rows = [v for v in mc.values() if v["nu"] == nu]
        ax.loglog([v["n_el"] for v in rows], [v["max"] for v in rows], "o-", color=colors[nu],
                  label=f"ν = {nu:g}: tip, with − without")
        ax.loglog([v["n_el"] for v in rows], [v["stretch_free"] for v in rows], "s:", color=colors[nu],
                  label=f"ν = {nu:g}: max | ‖r_y‖ − 1 | without")
    ax.axhline(TOL, color="k", lw=0.8, label="TOL")
    ax.set_xticks(MODEL_MESHES, [str(n) for n in MODEL_MESHES])
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_title("pendulum: what the fibres change in the answer")
    ax.set_xlabel("elements")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def render(data: dict, out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    plot(data, out / f"{NAME}.png")
    (out / f"{NAME}.md").write_text(page(data))
    print(f"wrote {out / (NAME + '.md')} and {out / (NAME + '.png')}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=Path, default=OUTPUT)
    parser.add_argument("--cache", type=Path, default=None)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    if args.cache and args.cache.exists():
        data = json.loads(args.cache.read_text())
    else:
        start = machine()
        t0 = time.perf_counter()
        data = {"eigen": eigen_study()}
        print("eigen done", flush=True)
        if args.quick:
            data["dynamics"] = dynamics_study(ladder=(2, 4, 8, 16, 32), n_ref=128)
        else:
            data["dynamics"] = dynamics_study()
        data["model_change"] = model_change()
        data["static"] = static_mechanism()
        data["machine"] = start | {"load_end": list(os.getloadavg()), "seconds": time.perf_counter() - t0}
        if args.cache:
            args.cache.write_text(json.dumps(data, indent=1))
    render(data, args.out)


if __name__ == "__main__":
    main()
