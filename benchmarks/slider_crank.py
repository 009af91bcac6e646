"""Flexible slider-crank study: slider position and rod midpoint deflection for soft and stiff rods.

Rigid crank l1 = 0.15 m driven from rest to 150 rad/s (spin-up profile, T_s = 0.02 s) from 90 degrees, ANCF
cable2d rod l2 = 0.30 m (circular, d = 1 cm, rho = 2770 kg/m^3), massless slider on the x axis; generalized-
alpha rho_inf = 0.8, h = 1e-4 s, 8 elements. Writes docs/studies/slider_crank.md and slider_crank.png.
Run: python benchmarks/slider_crank.py
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from ancfgen.study.models import slider_crank_run

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    cases = {"soft, E = 2e9 Pa": 2e9, "medium, E = 2e10 Pa": 2e10, "steel, E = 2e11 Pa": 2e11}
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    lines = ["# Flexible slider-crank", "",
             "Produced by `benchmarks/slider_crank.py` (rerun it to refresh). " + __doc__.split("\n\n")[1]
             .replace("\n", " "), "",
             "| rod | steps | Newton iterations | wall time [s] | max abs(x_s - x_rigid) [m] | max midpoint deflection [m] |",
             "|---|---|---|---|---|---|"]
    for i, (label, E) in enumerate(cases.items()):
        rows, r, seconds = slider_crank_run(E)
        if i == 0:
            ax1.plot(rows[:, 0], rows[:, 2], "k--", lw=1, label="rigid rod")
        ax1.plot(rows[:, 0], rows[:, 1], color=f"C{i}", label=label)
        ax2.plot(rows[:, 0], rows[:, 3] * 1e3, color=f"C{i}", label=label)
        lines.append(f"| {label} | {r.steps} | {r.newton_iterations} | {seconds:.2f} | "
                     f"{np.abs(rows[:, 1] - rows[:, 2]).max():.3e} | {np.abs(rows[:, 3]).max():.3e} |")
    ax1.set_ylabel("slider position x_s [m]")
    ax2.set_ylabel("rod midpoint deflection [mm]")
    ax2.set_xlabel("time [s]")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "studies" / "slider_crank.png", dpi=110)
    lines += ["", "![slider position and rod deflection](slider_crank.png)", "",
              ("The stiff rod follows the rigid-rod kinematics x_s = l1 cos(theta) + sqrt(l2^2 - l1^2 sin^2(theta)) "
              "to micrometres; the deviation grows faster than the compliance (about 1/E^2 between 2e11 and 2e10) "
              "because the foreshortening of the inertial bending deflection dominates the axial compression. "
              "The soft rod bends visibly and its vibration shows in the slider's motion. Checked by "
              "tests/test_slider_crank.py."), ""]
    (ROOT / "docs" / "studies" / "slider_crank.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
