"""Spin-up study: cable2d and beam2d_full clamped to an accelerating hub, refined in elements and step size.

Run as ``python benchmarks/spin_up.py``. Runs the example scenes scenes/spin_up_cable2d.toml and
scenes/spin_up_beam2d_full.toml (through ``ancfgen.study.run.run_scene``, so exactly what ``ancfgen run`` does) with
the mesh and the step size replaced, prints the table and writes ``docs/studies/spin_up.md`` and
``docs/studies/spin_up.png``. The numbers are those of deterministic runs; nothing in the doc is timed or
dated (the wall times are printed only).

Observed in the hub's frame: p = R(-theta(t)) r_tip, the lag angle atan2(p_y, p_x) and the axial displacement
p_x - L. Steady-state reference: a bar turning at omega stretches by u(L) = rho omega^2 L^3 / (3 E) (derived
in tests/test_spin_up.py).
"""

from __future__ import annotations

import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np

from ancfgen.post.timeseries import read_timeseries
from ancfgen.scene import Scene
from ancfgen.study.models import hub_frame, spin_up_scene
from ancfgen.study.run import run_scene

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "studies" / "spin_up.md"
PLOT = ROOT / "docs" / "studies" / "spin_up.png"
VARIANTS = ("cable2d", "beam2d_full")
ELEMENTS = (4, 8, 16)
STEPS = (1e-2, 5e-3, 2.5e-3)
FINE = (16, 2.5e-3)  # the finest run: the plot and the reference for the differences


def run(variant: str, elements: int, h: float, rho_inf: float = 0.8) -> dict:
    scene = spin_up_scene(Scene.from_toml(ROOT / "scenes" / f"spin_up_{variant}.toml"), h, elements, rho_inf)
    with tempfile.TemporaryDirectory() as folder:
        t0 = time.perf_counter()
        _, result, out = run_scene(scene, folder, log=lambda *a, **k: None)
        wall = time.perf_counter() - t0
        col = read_timeseries(out / "timeseries.csv")
    hub = hub_frame(scene, col)
    angle = scene.joints[0].angle
    t, py, elongation = hub["t"], hub["transverse"], hub["elongation"]
    m, L = scene.material, scene.geometry.length
    rate = np.array([angle.rate(s) for s in t])
    out = {"variant": variant, "elements": elements, "h": h, "rho_inf": rho_inf,
           "converged": result.converged, "message": result.message, "steps": result.steps,
           "iterations": result.newton_iterations,
           "wall": wall, "t": t, "lag": hub["lag"], "axial": hub["axial"], "transverse": py,
           "elongation": elongation,
           "quasi_static": m.rho * rate**2 * L**3 / (3 * m.E),
           "stretch": m.rho * angle.omega_s**2 * L**3 / (3 * m.E),
           "T_s": angle.T_s, "E_total": col["E_total"], "E_kin": col["E_kin"], "W_joints": col["W_joints"]}
    if result.converged:
        after = t >= angle.T_s + 1.0
        peak = int(np.argmin(out["lag"]))
        out |= {"peak_lag": out["lag"][peak], "peak_time": t[peak], "peak_transverse": py[peak],
                "residual": np.abs(out["lag"][after]).max() / abs(out["lag"][peak]),
                "residual_transverse": np.abs(py[after]).max(),
                "axial_error": out["axial"][after].mean() / out["stretch"] - 1,
                "axial_std": out["axial"][after].std() / out["stretch"],
                "elongation_error": elongation[after].mean() / out["stretch"] - 1,
                "energy": (col["E_total"][-1] - col["E_total"][0]) / col["W_joints"][-1]}
    return out


def study() -> tuple[list[dict], list[dict]]:
    runs = []
    for variant in VARIANTS:
        for n in ELEMENTS:
            runs.append(run(variant, n, FINE[1]))
        for h in STEPS:
            if h != FINE[1]:
                runs.append(run(variant, FINE[0], h))
    extra = [run("cable2d", 8, 5e-3, rho_inf=1.0), run("cable2d", 8, 1e-2, rho_inf=1.0),
             run("cable2d", FINE[0], 5e-3, rho_inf=1.0)]
    for r in runs + extra:
        line = (f"{r['variant']:12s} {r['elements']:3d} el  h = {r['h']:.4g}  rho_inf = {r['rho_inf']}: "
                f"{r['message']}")
        if r["converged"]:
            line += (f"; peak lag {r['peak_lag']:.6f} rad at {r['peak_time']:.3f} s, "
                     f"axial {r['axial_error']:+.2e}, elongation {r['elongation_error']:+.2e}")
        print(line + f"; {r['wall']:.1f} s")
    return runs, extra


def lag_diff(run: dict, ref: dict) -> float:
    """Largest difference of the lag histories, relative to the reference's peak lag."""
    return float(np.abs(np.interp(ref["t"], run["t"], run["lag"]) - ref["lag"]).max() / abs(ref["peak_lag"]))


def table(runs: list[dict]) -> str:
    fine = {v: next(r for r in runs if r["variant"] == v and (r["elements"], r["h"]) == FINE)
            for v in VARIANTS}
    lines = [("| element | elements | h [s] | peak lag [rad] | at t [s] | tip behind [m] | lag vs finest | "
             "residual lag / peak | residual transverse [mm] | mean axial / (rho w^2 L^3 / 3E) - 1 | "
             "axial oscillation / stretch | mean elongation / (rho w^2 L^3 / 3E) - 1 | energy lost / hub work | "
             "iterations per step |"),
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(runs, key=lambda r: (VARIANTS.index(r["variant"]), r["elements"], -r["h"])):
        diff = lag_diff(r, fine[r["variant"]])
        lines.append(
            f"| {r['variant']} | {r['elements']} | {r['h']:g} | {r['peak_lag']:.5f} | {r['peak_time']:.2f} | "
            f"{-r['peak_transverse']:.4f} | {diff:.1e} | {r['residual']:.2e} | "
            f"{1e3 * r['residual_transverse']:.2f} | {r['axial_error']:+.1e} | {r['axial_std']:.1e} | "
            f"{r['elongation_error']:+.1e} | {-r['energy']:.1e} | "
            f"{r['iterations'] / r['steps']:.2f} |")
    return "\n".join(lines)


def plot(runs: list[dict]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fine = [next(r for r in runs if r["variant"] == v and (r["elements"], r["h"]) == FINE) for v in VARIANTS]
    coarse = [next(r for r in runs if r["variant"] == v and (r["elements"], r["h"]) == (4, FINE[1]))
              for v in VARIANTS]
    fig, (ax, bx, cx) = plt.subplots(3, 1, figsize=(8, 10), sharex=True)
    for i, (r, c) in enumerate(zip(fine, coarse)):
        style = "-" if i == 0 else "--"
        ax.plot(r["t"], r["lag"], style, color=f"C{i}", label=f"{r['variant']}, {r['elements']} elements")
        ax.plot(c["t"], c["lag"], ":", color=f"C{i}", lw=1, label=f"{c['variant']}, {c['elements']} elements")
        bx.plot(r["t"], 1e3 * r["elongation"], style, color=f"C{i}", lw=1, label=r["variant"])
        cx.plot(r["t"], 1e3 * r["transverse"], style, color=f"C{i}", lw=1, label=r["variant"])
    bx.plot(fine[0]["t"], 1e3 * fine[0]["quasi_static"], "k:", lw=1.5,
            label="rho theta'(t)^2 L^3 / (3E) (quasi-static stretch)")
    ax.set_ylabel("tip lag angle [rad]")
    ax.set_title(f"spin-up to 6 rad/s in T_s = 15 s (h = {FINE[1]:g} s, rho_inf = 0.8)")
    bx.set_ylabel("elongation int (|r_x| - 1) dx [mm]")
    cx.set_ylabel("tip transverse displacement [mm]")
    cx.set_ylim(-8, 8)
    cx.set_title("transverse, zoomed: the residual vibration after T_s", fontsize=10)
    cx.set_xlabel("t [s]")
    for a in (ax, bx, cx):
        a.axvline(15.0, color="0.6", lw=0.8)
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(PLOT, dpi=100)
    plt.close(fig)


def document(runs: list[dict], extra: list[dict]) -> str:
    by = {(r["variant"], r["elements"], r["h"]): r for r in runs}
    c, b = by[("cable2d", *FINE)], by[("beam2d_full", *FINE)]
    c4, b4 = by[("cable2d", 4, FINE[1])], by[("beam2d_full", 4, FINE[1])]
    c_coarse = by[("cable2d", FINE[0], STEPS[0])]
    diff = lag_diff(b, c)
    fore = [r["axial_error"] - r["elongation_error"] for r in (c, b)]
    survived = [r for r in extra if r["converged"]]
    failed = [r for r in extra if not r["converged"]]
    survived_text = "; ".join(f"{r['elements']} elements, h = {r['h']:g} s: {abs(r['energy']):.1e} of the "
                              f"hub's work" for r in survived)
    failed_text = "; ".join(f"{r['elements']} elements, h = {r['h']:g} s: {r['message'].split(':')[0]}"
                            for r in failed)
    values = {
        "STRETCH": f"{1e3 * c['stretch']:.4f}", "TABLE": table(runs), "N": str(FINE[0]), "H": f"{FINE[1]:g}",
        "CPEAK": f"{c['peak_lag']:.4f}", "BPEAK": f"{b['peak_lag']:.4f}", "CTIME": f"{c['peak_time']:.2f}",
        "BTIME": f"{b['peak_time']:.2f}", "CBEHIND": f"{-c['peak_transverse']:.3f}",
        "BBEHIND": f"{-b['peak_transverse']:.3f}", "CRES": f"{1e3 * c['residual_transverse']:.1f}",
        "BRES": f"{1e3 * b['residual_transverse']:.1f}", "CRESP": f"{100 * c['residual']:.2f}",
        "BRESP": f"{100 * b['residual']:.2f}", "CELONG": f"{c['elongation_error']:+.1e}",
        "BELONG": f"{b['elongation_error']:+.1e}", "HCOARSE": f"{STEPS[0]:g}",
        "CELONG_COARSE": f"{c_coarse['elongation_error']:+.1e}", "CFORE": f"{fore[0]:+.1e}",
        "BFORE": f"{fore[1]:+.1e}", "CSTD": f"{c['axial_std']:.0e}", "DIFF": f"{100 * diff:.2f}",
        "B4": f"{100 * (1 - b4['peak_lag'] / c4['peak_lag']):.1f}", "B4PEAK": f"{b4['peak_lag']:.4f}",
        "C4PEAK": f"{c4['peak_lag']:.4f}", "AXMIN": f"{1e3 * c['axial'].min():.1f}", "STEPDIFF": f"{lag_diff(c_coarse, c):.1e}",
        "C4DIFF": f"{lag_diff(c4, c):.1e}", "C8DIFF": f"{lag_diff(by[('cable2d', 8, FINE[1])], c):.1e}",
        "B4DIFF": f"{lag_diff(b4, b):.1e}", "B8DIFF": f"{lag_diff(by[('beam2d_full', 8, FINE[1])], b):.1e}", "SURVIVED": survived_text or "none", "FAILED": failed_text,
    }
    text = textwrap.dedent("""\
        # Spin-up of a flexible beam: cable2d and beam2d_full

        Produced by `benchmarks/spin_up.py` (do not edit by hand; rerun the script). Deterministic runs of the
        example scenes [`scenes/spin_up_cable2d.toml`](../../scenes/spin_up_cable2d.toml) and
        [`scenes/spin_up_beam2d_full.toml`](../../scenes/spin_up_beam2d_full.toml) with the number of elements
        and the step size replaced; the test is `tests/test_spin_up.py` (8 elements, h = 5e-3 s).

        ## Setup

        The classical spin-up manoeuvre (Simo & Vu-Quoc, J. Appl. Mech. 53 (1986) 849, and the ANCF studies
        after it): a straight beam of length L = 10 m, EA = 2.8e7 N, EI = 1.4e4 N m², ρA = 1.2 kg/m, clamped
        at x = 0 to a hub whose angle follows

            θ(t) = (ω_s/T_s) (t²/2 + (T_s/2π)² (cos(2πt/T_s) − 1))  for t < T_s,  ω_s t − ω_s T_s/2 after,

        with ω_s = 6 rad/s and T_s = 15 s, to t = 20 s (`ancfgen/model/profiles.py`). As a square section of side
        h = sqrt(12 EI/EA) = 0.0775 m: E = 4.667e9 Pa, ρ = 200 kg/m³, ν = 0; beam2d_full in plane stress,
        whose shear stiffness is then GA = EA/2 = 1.4e7 N with no correction factor (Simo & Vu-Quoc: 1e7 N),
        which at L/h = 129 hardly matters. The clamp is the rheonomic clamp of `ancfgen.model.constraints` (the
        root position held, each root gradient turned by θ(t), its length free). Generalized-α with
        ρ∞ = 0.8, full Newton.

        The tip is observed in the hub's frame, p = R(−θ(t)) r_tip: the lag angle atan2(p_y, p_x) (negative:
        behind the rigidly turning beam), the axial displacement p_x − L and the transverse one p_y. A bar
        turning at constant ω carries the centrifugal load ρAω²x; with a free tip N(x) = ρAω²(L² − x²)/2, so
        ε(x) = ρω²(L² − x²)/(2E) and the beam stretches by ∫ε dx = ρω²L³/(3E) = @STRETCH@ mm: the steady
        state the beam should settle to after T_s. The elongation is measured as ∫(|r_x| − 1) dx along the
        centre line (Simpson's rule over the nodes' slopes).

        ## Results

        @TABLE@

        Columns: the most negative lag angle, its time and the tip's distance behind the rigid beam there
        (−p_y); "lag vs finest": the largest difference of the lag history from the @N@-element,
        h = @H@ s run of the same element, relative to its peak; "residual": the largest |lag| (relative to
        the peak) and |p_y| from T_s + 1 s on; the tip's mean axial displacement from T_s + 1 s on against
        ρω²L³/(3E), the standard deviation about it, and the same for the elongation; "energy lost": the change
        of E_total = E_kin + E_strain − W_joints over the run (the hub's work W_joints is the energy put in)
        relative to W_joints, i.e. the numerical dissipation of ρ∞ = 0.8.

        ![tip lag, axial and transverse displacement in the hub frame](spin_up.png)

        ## Reading the results

        **The tip lags during the spin-up.** While the hub accelerates, the beam bends backwards: the lag
        angle is negative from the first step until about 14.5 s, when θ'' has almost vanished, and peaks at
        @CPEAK@ rad (cable2d) and @BPEAK@ rad (beam2d_full) at t = @CTIME@ s and @BTIME@ s, a tip @CBEHIND@ m
        and @BBEHIND@ m behind the rigid beam (@N@ elements, h = @H@ s). The lag history is converged ("lag vs
        finest"): at @N@ elements, h = @HCOARSE@ s changes it by @STEPDIFF@ of the peak; cable2d needs few
        elements (@C4DIFF@ of the peak at 4, @C8DIFF@ at 8), beam2d_full more (@B4DIFF@ at 4, @B8DIFF@ at 8).

        **It settles to the stretched steady state.** After T_s the hub turns at constant speed and the beam
        is left with a small bending vibration, @CRES@ mm at the tip (@CRESP@ % of the peak lag) for cable2d
        and @BRES@ mm (@BRESP@ %) for beam2d_full, about the axially stretched state. The elongation matches
        ρω²L³/(3E) to @CELONG@ (cable2d) and @BELONG@ (beam2d_full) relative at h = @H@ s: the size of what the
        formula neglects (the stretch's own effect on the radius, +6e-5 to first order, and for the Green
        strain of beam2d_full the strain measure, of the order of ε ≈ 8e-5). With larger steps the elongation
        comes out too large by an error that falls as h² (@CELONG_COARSE@ for cable2d at h = @HCOARSE@ s): the
        integrator's error on the circular motion of the nodes, O((ω h)²). The tip moves out by a little less
        than the elongation (@CFORE@ and @BFORE@ of the stretch): the residual bending vibration w pulls it in
        by its foreshortening ∫w'²/2 dx, about 4e-7 m for a 3.7 mm amplitude. The axial displacement
        oscillates about its mean by @CSTD@ of the stretch. During the spin-up the elongation follows the
        quasi-static stretch ρθ'(t)²L³/(3E) of the instantaneous rate (second panel): the axial modes (the
        first at 759 rad/s) are far faster than the manoeuvre; the tip's axial displacement, on the other
        hand, is then dominated by the foreshortening of the bent beam (@AXMIN@ mm at its lowest).

        **cable2d and beam2d_full agree.** The lag histories of the two elements differ by @DIFF@ % of the
        peak lag at @N@ elements. At 4 elements the beam2d_full peak is @B4@ % smaller than cable2d's (@B4PEAK@
        against @C4PEAK@ rad): the fully-parameterized element is stiffer in bending on coarse meshes (see
        [beam2d_full_convergence.md](beam2d_full_convergence.md)), and converges to the same answer. It costs
        more per step (12 instead of 8 coordinates per node, a 2D quadrature) and slightly more Newton
        iterations per step (last column).

        **Numerical dissipation.** With ρ∞ = 0.8 the run loses a small fraction of the hub's work to the
        integrator, falling as h² ("energy lost"). Without dissipation, ρ∞ = 1, the unresolved axial modes are
        left undamped, and the index-3 trapezoidal rule is not robust on this problem. Runs of cable2d with
        ρ∞ = 1 that reach t = 20 s: @SURVIVED@; that stop early (the step size fell below h_min after Newton
        failures): @FAILED@. The example scenes therefore use ρ∞ = 0.8.
        """)
    for key, value in values.items():
        text = text.replace(f"@{key}@", value)
    return text


def main() -> None:
    runs, extra = study()
    plot(runs)
    text = document(runs, extra)
    DOC.write_text(text)
    print(f"wrote {DOC.relative_to(ROOT)} and {PLOT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
