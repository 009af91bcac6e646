"""Large-strain laws (symbolic/materials: neo_hookean, mooney_rivlin, biot) through real element kernels: homogeneous
deformations against the closed-form stresses written out here (not derived by the pipeline), Taylor tests of
the kernels' forces and tangents, and the errors for input that the laws cannot take.

A homogeneous deformation x = F X maps every nodal vector of a straight or flat reference (positions and
gradients alike) by F, and the element's energy is W = V Psi(F). Its generalized forces Q = dW/de then give
the first Piola-Kirchhoff stress: for a homogeneous variation dF the coordinates vary by de = (I (x) dF) e_ref
and Q . de = V P : dF, so P_ij = Q . (I (x) e_i e_j^T) e_ref / V.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from ancfgen.kernels.variants import OptionError
from ancfgen.model import surface
from ancfgen.model import volume as solids
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.scene import Scene, SceneError
from ancfgen.symbolic.materials import get_law, is_quadratic
from ancfgen.symbolic.mechanics import embed, planar_energy

E_MOD, NU = 3.0e6, 0.45  # a rubber-like E and nu (Pa)
MU, LAM = E_MOD / (2 * (1 + NU)), E_MOD * NU / ((1 + NU) * (1 - 2 * NU))
K = E_MOD / (3 * (1 - 2 * NU))
C01 = 0.3 * MU / 2  # Mooney-Rivlin: c10 = mu/2 - c01


def _stretches(F: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The principal stretches u_a and directions (columns) of U = sqrt(F^T F), from NumPy's eigh of C."""
    w, V = np.linalg.eigh(F.T @ F)
    return np.sqrt(w), V


def second_piola(law: str, F: np.ndarray) -> np.ndarray:
    """S = 2 dPsi/dC, written out by hand (the laws' docstrings):
    neo-Hookean      S = mu (I - C^-1) + lambda ln J C^-1  (Bonet & Wood 2008, sec. 6.4.3);
    Mooney-Rivlin    S = 2 c10 J^(-2/3) (I - I1/3 C^-1) + 2 c01 J^(-4/3) (I1 I - C - 2/3 I2 C^-1) + K J (J - 1) C^-1;
    Biot             T = lambda tr(U - I) I + 2 mu (U - I) = (S U + U S) / 2, U = sqrt(C) from the spectral
                     decomposition: in U's principal frame T is diagonal and S_aa = T_aa / u_a."""
    C = F.T @ F
    Ci, J, eye = np.linalg.inv(C), np.linalg.det(F), np.eye(3)
    if law == "neo_hookean":
        return MU * (eye - Ci) + LAM * np.log(J) * Ci
    if law == "biot":
        u, V = _stretches(F)
        T = LAM * np.sum(u - 1) + 2 * MU * (u - 1)
        return V @ np.diag(T / u) @ V.T
    c10 = MU / 2 - C01
    i1 = np.trace(C)
    i2 = (i1**2 - np.sum(C * C)) / 2
    return (2 * c10 * J ** (-2 / 3) * (eye - i1 / 3 * Ci) + 2 * C01 * J ** (-4 / 3) * (i1 * eye - C - 2 / 3 * i2 * Ci)
            + K * J * (J - 1) * Ci)


def energy_density(law: str, F: np.ndarray) -> float:
    """Psi(F) of the laws' docstrings."""
    C = F.T @ F
    J, i1 = np.linalg.det(F), np.trace(C)
    if law == "neo_hookean":
        return MU / 2 * (i1 - 3) - MU * np.log(J) + LAM / 2 * np.log(J) ** 2
    if law == "biot":
        u = _stretches(F)[0]
        return LAM / 2 * np.sum(u - 1) ** 2 + MU * np.sum((u - 1) ** 2)
    i2 = (i1**2 - np.sum(C * C)) / 2
    return (MU / 2 - C01) * (J ** (-2 / 3) * i1 - 3) + C01 * (J ** (-4 / 3) * i2 - 3) + K / 2 * (J - 1) ** 2


def test_the_closed_forms_here_agree_with_each_other():
    """S of second_piola is 2 dPsi/dC of energy_density (central differences in F: dPsi = (F S) : dF)."""
    F = np.array([[1.3, 0.2, -0.1], [0.05, 0.9, 0.3], [0.1, -0.2, 1.1]])
    for law in ("neo_hookean", "mooney_rivlin", "biot"):
        h, P = 1e-6, F @ second_piola(law, F)
        for i in range(3):
            for j in range(3):
                d = np.zeros((3, 3))
                d[i, j] = h
                fd = (energy_density(law, F + d) - energy_density(law, F - d)) / (2 * h)
                assert abs(fd - P[i, j]) < 1e-7 * np.abs(P).max()


# the homogeneous states of the issue: uniaxial stretch to 2, simple shear to 1, equibiaxial stretch
STATES = {
    "uniaxial": np.diag([2.0, 1.0, 1.0]),
    "shear": np.array([[1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
    "equibiaxial": np.diag([1.5, 1.5, 1.0]),
}
# (variant, options, law): a spatial beam, a plate, the planar beam in plane strain (F in the plane, F_33 = 1) and
# the solids;
# the Biot law on the planar beam only (materials/biot.py)
LAWS = ("neo_hookean", "mooney_rivlin")
PLANE_STRAIN = {"hypothesis": "plane_strain"}
CASES = [(v, o, law) for v, o in (("beam3243", {}), ("plate3443", {}), ("beam2d_full", PLANE_STRAIN),
                                  ("brick8", {}), ("brick27", {}), ("brick3843", {})) for law in LAWS]
CASES.append(("beam2d_full", PLANE_STRAIN, "biot"))
IDS = [f"{v}-{law}" for v, _, law in CASES]


def _material(law: str) -> Material:
    return Material(E_MOD, NU, 1000.0, law=law, c01=C01 if law == "mooney_rivlin" else 0.0)


def _one_element(variant: str, options: dict[str, str], law: str) -> tuple[Assembly, float]:
    """One element of the variant on a straight (beams), flat (plate) or box (solid) reference, and its volume."""
    el = ElementType(variant, options, law=law, strategy="quadrature")
    if solids.is_solid(el.info):
        # a stockier box than the beams' section: the random perturbation of the Taylor test (0.02) stays small
        # against the 27-node brick's node spacing
        m = solids.volume_mesh(el, solids.box(0.7, 0.4, 0.3), 1, 1, 1, _material(law))
        volume = 0.7 * 0.4 * 0.3
    elif el.info.sizes[1] == "W":  # a plate
        m = surface.surface_mesh(el, surface.rectangle(0.8, 0.5), 1, 1, 0.04, _material(law))
        volume = 0.8 * 0.5 * 0.04
    else:
        d = el.dim
        m = straight_line(el, [0.0] * d, [0.7] + [0.0] * (d - 1), 1, _material(law), Section("rectangle", 0.1, 0.05))
        volume = 0.7 * 0.1 * 0.05
    return Assembly(m, np.zeros(m.n_dof, bool)), volume


def _mapped(e_ref: np.ndarray, F: np.ndarray) -> np.ndarray:
    """Every nodal vector (its spatial components) mapped by F."""
    d = F.shape[0]
    return (e_ref.reshape(-1, d) @ F.T).ravel()


def _stress_and_energy(asm: Assembly, F: np.ndarray, volume: float) -> tuple[np.ndarray, float]:
    """P_ij = Q . (I (x) e_i e_j^T) e_ref / V and W / V of the element(s) of ``asm`` at x = F X."""
    d = F.shape[0]
    Q, _, W = asm.internal(_mapped(asm.e_ref, F), tangent=False, energy=True)
    P = np.empty((d, d))
    for i in range(d):
        for j in range(d):
            dF = np.zeros((d, d))
            dF[i, j] = 1.0
            P[i, j] = Q @ _mapped(asm.e_ref, dF) / volume
    return P, W / volume


@pytest.mark.parametrize("variant, options, law", CASES, ids=IDS)
def test_homogeneous_deformations_give_the_closed_form_stress(variant, options, law):
    """P = F S and W = V Psi from the element's kernels equal the closed forms to 1e-12 relative."""
    asm, volume = _one_element(variant, options, law)
    d = asm.element.dim
    stretched = asm.internal(_mapped(asm.e_ref, STATES["uniaxial"][:d, :d]), tangent=False)[0]
    assert np.abs(asm.internal(asm.e_ref, tangent=False)[0]).max() <= 1e-12 * np.abs(stretched).max()  # stress-free
    for name, F3 in STATES.items():
        F = F3[:d, :d]
        P, W = _stress_and_energy(asm, F, volume)
        expected = (F3 @ second_piola(law, F3))[:d, :d]
        assert np.abs(P - expected).max() <= 1e-12 * np.abs(expected).max(), (name, P, expected)
        assert abs(W - energy_density(law, F3)) <= 1e-12 * energy_density(law, F3), name


@pytest.mark.parametrize("stretch", [0.6, 1.5, 2.0])
def test_the_biot_law_is_the_cables_biot_axial_strain_in_one_dimension(stretch):
    """nu = 0, x = diag(stretch, 1) X: beam2d_full's Biot law (plane strain) and cable2d's Biot axial strain
    eps = |r_x| / |rbar_x| - 1 store the same energy per volume, E/2 (stretch - 1)^2, and carry the same
    axial stress P_11 = E (stretch - 1), both from their kernels."""
    section, E = Section("rectangle", 0.1, 0.05), 2.0e11
    beam = ElementType("beam2d_full", PLANE_STRAIN, law="biot", strategy="quadrature")
    cable = ElementType("cable2d", {"axial_strain": "biot"})
    F = np.diag([stretch, 1.0])
    values = []
    for el in (beam, cable):
        m = straight_line(el, [0.0, 0.0], [0.7, 0.0], 1, Material(E, 0.0, 1000.0), section)
        P, W = _stress_and_energy(Assembly(m, np.zeros(m.n_dof, bool)), F, 0.7 * section.area)
        values.append((P[0, 0], W))
    (p_beam, w_beam), (p_cable, w_cable) = values
    assert abs(w_beam - E / 2 * (stretch - 1) ** 2) <= 1e-12 * w_beam
    assert abs(w_beam - w_cable) <= 1e-12 * w_beam
    assert abs(p_beam - E * (stretch - 1)) <= 1e-12 * abs(p_beam)
    assert abs(p_beam - p_cable) <= 1e-12 * abs(p_beam)


@pytest.mark.parametrize("variant, options, law", CASES, ids=IDS)
def test_taylor_remainders_of_forces_and_tangent_have_slope_two(variant, options, law):
    """|Q(e + h d) - Q(e) - h K d| = O(h^2), |W(e + h d) - W(e) - h Q.d| = O(h^2) at a state of large strain
    (a stretch of 1.4 and a shear of 0.3, plus a random perturbation); K symmetric."""
    asm, _ = _one_element(variant, options, law)
    d = asm.element.dim
    F = (np.array([[1.4, 0.3, 0.0], [0.0, 0.9, 0.1], [0.0, 0.0, 1.1]]))[:d, :d]
    rng = np.random.default_rng(7)
    e = _mapped(asm.e_ref, F) + 0.02 * rng.standard_normal(asm.n_dof)
    step = rng.standard_normal(asm.n_dof)
    Q, Kt, W = asm.internal(e, energy=True)
    hs = [1e-3 / 2**k for k in range(5)]
    rq, rw = [], []
    for h in hs:
        Qh, _, Wh = asm.internal(e + h * step, tangent=False, energy=True)
        rq.append(np.linalg.norm(Qh - Q - h * (Kt @ step)))
        rw.append(abs(Wh - W - h * Q @ step))
    assert 1.9 < np.polyfit(np.log(hs), np.log(rq), 1)[0] < 2.1, rq
    assert 1.9 < np.polyfit(np.log(hs), np.log(rw), 1)[0] < 2.1, rw
    assert np.allclose((Kt - Kt.T).toarray(), 0, atol=1e-12 * abs(Kt).max())


def test_mooney_rivlin_with_c01_zero_and_neo_hookean_share_the_small_strain_limit():
    """Both linearize to Hooke's law with E and nu: at a strain of 1e-6 their forces agree to O(strain)."""
    el_nh = ElementType("beam3243", law="neo_hookean", strategy="quadrature")
    el_mr = ElementType("beam3243", law="mooney_rivlin", strategy="quadrature")
    section = Section("rectangle", 0.1, 0.05)
    m_nh = straight_line(el_nh, [0.0] * 3, [0.7, 0, 0], 1, _material("neo_hookean"), section)
    m_mr = straight_line(el_mr, [0.0] * 3, [0.7, 0, 0], 1, _material("mooney_rivlin"), section)
    F = np.eye(3) + 1e-6 * np.array([[1.0, 0.5, 0.2], [0.1, -0.4, 0.3], [0.0, 0.2, 0.7]])
    q_nh = Assembly(m_nh, np.zeros(m_nh.n_dof, bool)).internal(_mapped(m_nh.e_ref, F), tangent=False)[0]
    q_mr = Assembly(m_mr, np.zeros(m_mr.n_dof, bool)).internal(_mapped(m_mr.e_ref, F), tangent=False)[0]
    assert np.abs(q_nh - q_mr).max() < 1e-5 * np.abs(q_nh).max()


@pytest.mark.parametrize("material, key", [
    (Material(E_MOD, 0.5, 1000.0), "nu = 0.5"),
    (Material(E_MOD, 0.6, 1000.0), "nu = 0.6"),
    (Material(-E_MOD, NU, 1000.0), "E = -3000000.0"),
    (Material(E_MOD, NU, -1.0), "rho = -1.0"),
    (Material(E_MOD, NU, 1000.0, c01=-1.0), "c01 = -1.0"),
    (Material(E_MOD, NU, 1000.0, c01=MU), "c01 = "),
])
def test_material_values_a_law_cannot_take_are_errors_naming_the_key(material, key):
    el = ElementType("beam3243", law="mooney_rivlin", strategy="quadrature")
    with pytest.raises(ValueError, match="material " + key.replace("(", r"\(")):
        straight_line(el, [0.0] * 3, [0.7, 0, 0], 1, material, Section("rectangle", 0.1, 0.05))


def test_a_constant_of_another_law_is_an_error():
    with pytest.raises(ValueError, match="material c01 = 5.0 is a constant of the law mooney_rivlin, not of svk"):
        straight_line(ElementType("beam3243"), [0.0] * 3, [0.7, 0, 0], 1, Material(E_MOD, NU, 1000.0, c01=5.0),
                      Section("rectangle", 0.1, 0.05))


def test_plane_stress_of_a_non_quadratic_law_is_refused_by_name():
    """Plane stress condenses S_33 = 0 in closed form only for a law quadratic in E: beam2d_full refuses the
    large-strain laws under plane stress (its default) and takes them in plane strain; the thin shell and the
    linear beam (plane stress / moduli always) do not pair with them at all."""
    with pytest.raises(OptionError, match="'neo_hookean' is not quadratic in the strain, and beam2d_full with "
                                          "hypothesis = plane_stress needs a law that is") as info:
        ElementType("beam2d_full", law="neo_hookean")
    assert info.value.key == "law"
    for variant in ("plate3433", "beam2d_linear"):
        with pytest.raises(OptionError, match=f"'mooney_rivlin' is not quadratic in the strain, and {variant} needs"):
            ElementType(variant, law="mooney_rivlin")


def test_the_planar_forms_of_a_non_quadratic_law():
    """Plane stress is refused by name (no closed S_33 = 0); plane strain is the 3D law at E_i3 = 0."""
    e11, e22, e12 = sp.symbols("e11 e22 e12", real=True)
    E2 = sp.Matrix([[e11, e12], [e12, e22]])
    c = {"E": sp.Symbol("E", positive=True), "nu": sp.Symbol("nu", positive=True)}
    law = get_law("neo_hookean")
    with pytest.raises(ValueError, match="material law neo_hookean is not quadratic in E_33: no closed plane-stress"):
        planar_energy(law, E2, c, "plane_stress")
    assert planar_energy(law, E2, c, "plane_strain") == law.energy(embed(E2), c)
    assert not is_quadratic("neo_hookean") and not is_quadratic("biot") and is_quadratic("svk")


def _plate_scene(**material) -> dict:
    return {"name": "p", "geometry": {"kind": "rectangle", "a": 1.0, "b": 0.5},
            "mesh": {"elements": [2, 1]}, "element": {"variant": "plate3443"},
            "material": {"E": E_MOD, "nu": NU} | material, "section": {"thickness": 0.01},
            "support": [{"edge": "x0", "kind": "clamp"}]}


@pytest.mark.parametrize("material, key, words", [
    ({"law": "mooney_rivlin", "c01": MU}, "[material.c01]", "must be in [0, mu/2]"),
    ({"law": "svk", "c01": 1.0}, "[material.c01]", "a constant of the law mooney_rivlin, not of svk"),
    ({"law": "neo_hookean", "nu": 0.5}, "[material.nu]", "(-1.0, 0.5)"),
    ({"law": "rubber"}, "[material.law]", "not one of"),
])
def test_scene_material_errors_name_their_key(material, key, words):
    with pytest.raises(SceneError) as err:
        Scene.from_dict(_plate_scene(**material), source="plate.toml")
    assert key in str(err.value) and words in str(err.value), str(err.value)


def test_scene_takes_the_large_strain_laws():
    scene = Scene.from_dict(_plate_scene(law="mooney_rivlin", c01=C01), source="plate.toml")
    assert scene.material.law == "mooney_rivlin" and scene.material.c01 == C01
