"""Publications III/V: for one element with Hookean (linear) material, the frequencies of transverse
deformation (the section stretching, r_y changing length) are about twice those of shear deformation (the
section turning against the centre line).

Reference computed here: the two section modes of a free element are, to leading order, the section's
pressure and shear waves across its height, so their frequency ratio is the wave-speed ratio
sqrt(C22 / mu): sqrt(2 (1 - nu) / (1 - 2 nu)) = 1.87 in plane strain (the 3D Hooke law with no out-of-plane
strain), sqrt(2 / (1 - nu)) = 1.69 in plane stress, at nu = 0.3. Modes are classified by their nodal r_y
components (stretch: along the section; turn: across it, alike at both nodes -- opposite turns are bending)
with the rest of the eigenvector small."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sl

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.mesh import Material, Section, straight_line

NU = 0.3


def section_mode_frequencies(variant, hypothesis, height=0.1):
    el = ElementType(variant, {"hypothesis": hypothesis})
    mesh = straight_line(el, [0.0, 0.0], [1.0, 0.0], 1, Material(2.0e11, NU, 7800.0),
                         Section("rectangle", height, 0.05))
    asm = Assembly(mesh, np.zeros(mesh.n_dof, bool))
    K = asm.internal(mesh.e_ref, tangent=True)[1].toarray()
    w2, V = sl.eigh(K, asm.mass_matrix().toarray())
    iy = [mesh.dof(k, "r_y", i) for k in range(2) for i in range(2)]
    shear, transverse = [], []
    for lam, v in zip(w2, V.T):
        v = v / np.linalg.norm(v)
        ry, rest = v[iy].reshape(2, 2), np.linalg.norm(np.delete(v, iy))
        if rest < 0.2 and np.abs(ry[:, 0]).sum() > 1.3 and ry[0, 0] * ry[1, 0] > 0:  # both turn alike
            shear.append(np.sqrt(lam))
        elif rest < 0.2 and np.abs(ry[:, 1]).sum() > 1.3:
            transverse.append(np.sqrt(lam))
    assert shear and transverse, "section modes not found"
    return min(shear), min(transverse)


@pytest.mark.parametrize("variant", ["beam2d_full", "beam2d_linear"])
@pytest.mark.parametrize("hypothesis", ["plane_strain", "plane_stress"])
def test_transverse_frequencies_are_about_twice_the_shear_frequencies(variant, hypothesis):
    """Measured at L/H = 10: plane strain 1.844 (beam2d_full), 1.863 (beam2d_linear); plane stress 1.663,
    1.683 -- within 2 % of the wave-speed ratio, and 'about two' for the 3D-like plane strain case."""
    shear, transverse = section_mode_frequencies(variant, hypothesis)
    predicted = np.sqrt(2 * (1 - NU) / (1 - 2 * NU)) if hypothesis == "plane_strain" else np.sqrt(2 / (1 - NU))
    assert transverse / shear == pytest.approx(predicted, rel=0.02)
    if hypothesis == "plane_strain":
        assert 1.75 < transverse / shear < 2.1
