"""Section forces as sensors: how close each variant's two readouts come to the statics of a cantilever
(issue 13, item 5; ancfgen.model.readouts).

Run as ``python benchmarks/section_forces.py``. Writes ``docs/studies/section_forces.md`` from this run's
numbers (nothing is timed: the output is the same on every machine).

Cantilever L = 1 m along x, clamped at node 0 (`kind = "clamp"`), rectangle H = 0.05 m (the plane of the load)
by T = 0.03 m, E = 2e11 Pa, nu = 0.3, two linear load cases (P L^2 / EI = 1e-6: the geometric nonlinearity
is below the table's digits):

- tip: a force P = 1 N at the tip against -y: N = 0, Q = -P, M = -P (L - s);
- line: a line load q = 1 N/m against -y: N = 0, Q = -q (L - s), M = -q (L - s)^2 / 2.

Readouts: `node = k` at every element end (the element's generalized forces less its share of the
distributed load: equilibrium), `at = [s]` at 41 equally spaced stations (the element's stresses integrated
over the section, sampled as its kernels sample them; ancfgen.model.readouts). Entries: the largest error over
the stations of N and Q over P (or q L) and of M over P L (or q L^2).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ancfgen.kernels.variants import variant_info
from ancfgen.scene.build import Model
from ancfgen.scene.schema import Scene

ROOT = Path(__file__).resolve().parents[1]
OUTPUT = ROOT / "docs" / "studies" / "section_forces.md"
H, T = 0.05, 0.03
LOAD = 0.05  # P (N) and q (N/m): P L^2 / EI = 8e-7; N = P sin(theta) <= 4e-7 P, strains far above round-off
STATIONS = np.linspace(0.0, 1.0, 41)
CASES = [("cable2d", None), ("beam2d_full", "svk"), ("beam2d_full", "timoshenko"), ("beam2d_linear", "svk"),
         ("beam2d_svq", None), ("geb2d", None), ("beam3243", "svk"), ("beam3243", "timoshenko"),
         ("beam3333", "svk"), ("beam3333", "timoshenko"), ("cable3d", None)]
ELEMENTS = (4, 16)
STATION_VARIANTS = {"cable2d", "beam2d_full", "beam2d_linear", "beam3243", "beam3333", "cable3d"}  # a recovery


def _scene(variant: str, law: str | None, n_el: int, load: str) -> dict:
    info = variant_info(variant)
    dim = info.dim
    down = [0.0, -LOAD] + [0.0] * (dim - 2)
    loads = ([{"kind": "force", "node": -1, "value": down}] if load == "tip" else
             [{"kind": "line", "value": down}])
    per = info.n_nodes - 1
    sensors = [{"name": f"n{k}", "node": k * per, "quantity": "section"} for k in range(n_el + 1)]
    if variant in STATION_VARIANTS:
        sensors += [{"name": f"s{i}", "at": [float(s)], "quantity": "section"} for i, s in enumerate(STATIONS)]
    material = {"E": 2e11, "nu": 0.3, "rho": 7800.0} | ({"law": law} if law else {})
    options = {"hypothesis": "plane_stress"} if variant == "beam2d_full" and law == "timoshenko" else {}
    return {"name": "section_forces", "geometry": {"kind": "line", "start": [0.0] * dim,
                                                   "end": [1.0] + [0.0] * (dim - 1)},
            "mesh": {"elements": n_el}, "element": {"variant": variant, "options": options}, "material": material,
            "section": {"shape": "rectangle", "height": H, "width": T}, "fix": [{"node": 0, "kind": "clamp"}],
            "load": loads, "sensor": sensors, "solver": {"kind": "static"}}


def _reference(s: np.ndarray, load: str) -> tuple[np.ndarray, np.ndarray]:
    """(Q, M) of the linear cantilever at the stations s."""
    if load == "tip":
        return -np.ones_like(s), -(1.0 - s)
    return -(1.0 - s), -(1.0 - s) ** 2 / 2


def _errors(values: dict[str, list[float]], names: list[str], s: np.ndarray, load: str) -> tuple[float, ...]:
    """The largest |N|, |Q - Q_ref|, |M - M_ref| over the readouts ``names`` at the stations s."""
    rows = np.array([values[n] for n in names]) / LOAD
    Q_ref, M_ref = _reference(s, load)
    if rows.shape[1] == 2:  # a cable's (N, M)
        return float(np.max(np.abs(rows[:, 0]))), float("nan"), float(np.max(np.abs(rows[:, 1] - M_ref)))
    if rows.shape[1] == 3:  # planar (N, Q, M), a spatial cable's magnitudes
        Q, M = rows[:, 1], rows[:, 2]
    else:  # spatial: Q_y and M_z
        Q, M = rows[:, 1], rows[:, 5]
    return (float(np.max(np.abs(rows[:, 0]))), float(np.max(np.abs(Q - Q_ref))),
            float(np.max(np.abs(M - M_ref))))


def run() -> list[dict]:
    """Every case's errors."""
    out = []
    for variant, law in CASES:
        for n_el in ELEMENTS:
            for load in ("tip", "line"):
                data = _scene(variant, law, n_el, load)
                model = Model.from_scene(Scene.from_dict(data))
                result = model.solve()
                assert result.converged, (variant, law, n_el, load, result.message)
                values = {k: v["value"] for k, v in model.sensors(result.e).items()}
                nodes = [n for n in values if n.startswith("n")]
                s_nodes = np.linspace(0.0, 1.0, n_el + 1)
                if variant == "cable3d":  # magnitudes (nodes: |Q|, |M|; stations: EI times the change of |kappa|)
                    values = {n: [v[0], *(-np.abs(v[1:]))] for n, v in values.items()}
                row = {"variant": variant, "law": law or "", "elements": n_el, "load": load,
                       "node": _errors(values, nodes, s_nodes, load)}
                stations = [n for n in values if n.startswith("s")]
                row["at"] = _errors(values, stations, STATIONS, load) if stations else None
                out.append(row)
                print(row, flush=True)
    return out


def _cell(x: float) -> str:
    return "—" if math.isnan(x) else f"{x:.1e}"


def report(rows: list[dict]) -> str:
    """The study's page."""
    lines = [
        "# Section forces as sensors: nodes (equilibrium) and stations (stresses)",
        "",
        ("Generated by `python benchmarks/section_forces.py` (the setup is in its docstring): a clamped "
        "cantilever, L = 1 m, 0.05 m x 0.03 m, under a tip force P = 0.05 N or a line load q = 0.05 N/m, linear. "
        "Entries: the largest error over the readouts, N and Q over P (q L), M over P L (q L^2); "
        "`node` at every element end, `at` at 41 stations; — where the variant gives no such readout "
        "(a cable has no shear force; beam2d_svq, geb2d and the spatial cable's stations have no stress "
        "recovery)."),
        "",
        "| variant | law | elements | load | node: N | node: Q | node: M | at: N | at: Q | at: M |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        at = r["at"] or (float("nan"),) * 3
        lines.append(f"| {r['variant']} | {r['law']} | {r['elements']} | {r['load']} | "
                     + " | ".join(_cell(x) for x in (*r["node"], *at)) + " |")
    lines += [
        "",
        "Reading it:",
        "",
        ("- At nodes the readout is the equilibrium of the element before the node: its generalized internal "
         "forces less its share of the distributed loads. Q and M are exact to round-off (<= 6e-12) for every "
         "variant, mesh and load, whatever the element's stress field looks like. N is zero to the round-off of "
         "the stiff axial direction: 3e-5 P = 1.5e-6 N is an axial strain of 5e-15 on EA = 3e8 N."),
        ("- At stations the readout is what the element's stresses integrate to, each energy term sampled at its "
         "own Gauss stations along x and interpolated through them (as the kernels sample it). The cables' M is "
         "exact under the tip force (the cubic element holds the cubic deflection) and converges as h^2 under "
         "the line load (5.2e-3 -> 3.3e-4 from 4 to 16 elements: a linear curvature per element against a "
         "quadratic moment). beam3333 (2 stations per element, the reduced rule) is as good: Q and M within "
         "3e-7 under the tip force, the same h^2 of M under the line load."),
        ("- The fully parameterized beams with the full rule (beam2d_full, beam3243: 5 stations) and "
         "beam2d_linear carry the section's rotation in r_y, linear along the element: their bending moment is "
         "constant per element -- exact at its midpoint and (the mean of two sides) at interior nodes, off by "
         "Q L_e / 2 at the beam's ends (0.125 with 4 elements, 0.031 with 16). beam2d_full's and beam3243's "
         "shear force is zero at the clamped root, where the clamp holds r_y and r_x . r_y = 0, and up to 17 % off "
         "in the elements next to it, decaying along the beam (0.2 % at the tip): their stations show the "
         "element's own field, not the statics. Read their section forces at nodes."),
    ]
    return "\n".join(lines) + "\n"


def main() -> None:
    """Run the study and write the page."""
    OUTPUT.write_text(report(run()))
    print(f"wrote {OUTPUT}")


if __name__ == "__main__":
    main()
