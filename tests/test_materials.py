"""Material laws as their own axis (symbolic/materials/): the registry, the planar forms of a 3D law against
the textbook formulas, and the runtime pairing of a variant with a law."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from ancfgen.kernels.variants import OptionError, variant_info
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.symbolic.elements import VARIANTS, get_spec
from ancfgen.symbolic.materials import get_law, laws, laws_for
from ancfgen.symbolic.mechanics import embed, planar_energy

E, NU = sp.symbols("E nu", positive=True)
C = {"E": E, "nu": NU}
E11, E22, E12 = sp.symbols("e11 e22 e12", real=True)
E2 = sp.Matrix([[E11, E12], [E12, E22]])


def test_every_law_is_found_once_and_every_continuum_variant_pairs_with_all_of_its_measure():
    """Every law of a variant's measures, except where each of its flavors needs a law quadratic in E (the thin
    shell's plane stress, beam2d_linear's moduli): there St. Venant-Kirchhoff and the diagonal law only; the
    Biot law (measure biot) on the planar beam; the path-dependent laws (J2) on the variants with a history
    term only (beam3243 and the solids); the beam laws (measure beam: timoshenko) on the continuum beams with a
    centre-line term (beam2d_full, beam2d_linear, beam3243, beam3333)."""
    assert set(laws()) >= {"svk", "diagonal", "neo_hookean", "mooney_rivlin", "biot", "j2", "j2_thesis"}
    green = set(laws_for(("green",))) - {"j2", "j2_thesis"}
    assert green == {"svk", "diagonal", "neo_hookean", "mooney_rivlin"}
    plastic = green | {"j2", "j2_thesis"}
    assert set(laws_for(("beam",))) == {"timoshenko"}
    expected = {"beam2d_full": green | {"biot", "timoshenko"}, "beam2d_linear": {"svk", "diagonal", "timoshenko"},
                "beam3243": plastic | {"timoshenko"}, "beam3333": green | {"timoshenko"}, "plate3433": {"svk", "diagonal"}, "plate3443": green,
                "plate3443_shear": green, "brick8": plastic, "brick27": plastic, "brick3843": plastic}
    for name in VARIANTS:
        spec = get_spec(name)
        assert set(spec.laws) == expected.get(name, set()), name
        assert spec.laws[:1] == (("svk",) if name in expected else ())  # the default first
        assert variant_info(name).laws == spec.laws  # what the runtime reads is what the derivation emitted


def test_plane_stress_is_the_condensed_3d_law():
    """St. Venant-Kirchhoff: plane stress has lambda* = E nu / (1 - nu^2) (textbook), plane strain the 3D
    lambda; S_33 of the condensed strain vanishes. The diagonal law has no Poisson coupling: both hypotheses
    are the same, E/2 (E_11^2 + E_22^2) + 2 mu E_12^2."""
    mu = E / (2 * (1 + NU))
    tr, ee = E11 + E22, E11**2 + E22**2 + 2 * E12**2
    svk = get_law("svk")
    assert sp.simplify(planar_energy(svk, E2, C, "plane_stress") - (E * NU / (1 - NU**2) / 2 * tr**2 + mu * ee)) == 0
    lam = E * NU / ((1 + NU) * (1 - 2 * NU))
    assert sp.simplify(planar_energy(svk, E2, C, "plane_strain") - (lam / 2 * tr**2 + mu * ee)) == 0
    e33 = sp.Symbol("e33")
    s33 = sp.diff(svk.energy(embed(E2, e33), C), e33).subs(e33, -lam * tr / (lam + 2 * mu))
    assert sp.simplify(s33) == 0
    diagonal = get_law("diagonal")
    expected = E / 2 * (E11**2 + E22**2) + 2 * mu * E12**2
    for hypothesis in ("plane_stress", "plane_strain"):
        assert sp.simplify(planar_energy(diagonal, E2, C, hypothesis) - expected) == 0
    with pytest.raises(ValueError, match="unknown planar hypothesis"):
        planar_energy(svk, E2, C, "axisymmetric")


def _forces(variant: str, nu: float, law: str | None, seed: int = 4) -> np.ndarray:
    el = ElementType(variant, law=law, strategy="quadrature")
    d = el.dim
    m = straight_line(el, [0.0] * d, [1.0] + [0.0] * (d - 1), 3, Material(2.1e11, nu, 7850.0),
                      Section("rectangle", 0.1, 0.05))
    asm = Assembly(m, np.zeros(m.n_dof, bool))
    e = m.e_ref + 0.02 * np.random.default_rng(seed).standard_normal(m.n_dof)
    return asm.internal(e, tangent=False)[0]


@pytest.mark.parametrize("variant", ["beam2d_full", "beam3243", "beam3333"])
def test_a_variant_runs_with_each_law(variant):
    """Both laws coincide at nu = 0 (E/2 E:E) and differ at nu = 0.3, on the same random state."""
    a, b = _forces(variant, 0.0, "svk"), _forces(variant, 0.0, "diagonal")
    np.testing.assert_allclose(a, b, rtol=1e-11, atol=1e-11 * np.abs(a).max())
    a, b = _forces(variant, 0.3, "svk"), _forces(variant, 0.3, "diagonal")
    assert np.abs(a - b).max() > 1e-3 * np.abs(a).max()
    assert ElementType(variant).law == "svk"


def test_bad_laws_are_errors_that_name_the_law():
    with pytest.raises(OptionError, match=r"'rubber' is not one of \['svk', 'diagonal', 'j2', 'j2_thesis', 'mooney_rivlin', 'neo_hookean', 'timoshenko'\]") as info:
        ElementType("beam3243", law="rubber")
    assert info.value.key == "law"
    with pytest.raises(OptionError, match="cable2d has no continuum strain measure"):
        ElementType("cable2d", law="svk")
