"""Cross-section quantities that stress recovery needs, derived here and emitted as plain Python functions
(generated/sections.py).

Torsion of the H x T rectangle (Publication II's shear stresses, thesis eq. 3.2): the torsion function Phi with
Laplacian Phi = 1 in the section and Phi = 0 on its boundary is the minimizer of int (|grad Phi|^2 / 2 + Phi) dA.
Ritz with Phi = (y^2 - a^2)(z^2 - b^2) sum_k c_k y^i_k z^j_k (even monomials, TORSION_MONOMIALS; a = H/2,
b = T/2) gives the linear system K(a, b) c = f(a, b), derived here with a and b symbolic and solved at run time;
the field Phi, dPhi/dy, dPhi/dz, and int Phi dA (J = -4 int Phi dA) follow. One set of functions per number of
terms, 1 .. len(TORSION_MONOMIALS).

Lame constants of an isotropic material (mechanics.lame), for the section-frame stresses of Publication II.
"""

from __future__ import annotations

import sympy as sp

from .derive import cse_block
from .ir import LoadFunction
from .mechanics import lame

TORSION_MONOMIALS = ((0, 0), (2, 0), (0, 2), (2, 2), (4, 0), (0, 4))  # exponents of y, z: even (symmetry)


def torsion_functions(n_terms: int) -> list[LoadFunction]:
    """The Ritz system, field and integral of the torsion function with ``n_terms`` monomials."""
    y, z = sp.symbols("y z", real=True)
    a, b = sp.symbols("a b", positive=True)
    cs = sp.symbols(f"c0:{n_terms}", real=True)
    phi = (y**2 - a**2) * (z**2 - b**2) * sum(c * y**i * z**j for c, (i, j) in zip(cs, TORSION_MONOMIALS))
    energy = sp.integrate(sp.expand((sp.diff(phi, y) ** 2 + sp.diff(phi, z) ** 2) / 2 + phi), (y, -a, a), (z, -b, b))
    K, f = sp.linear_eq_to_matrix([sp.diff(energy, c) for c in cs], cs)
    names = [str(c) for c in cs]
    return [
        LoadFunction(f"torsion_system_{n_terms}", f"Ritz system K c = f of the torsion function, {n_terms} terms "
                     "(K row-major, then f)", ("a", "b"),
                     tuple(f"K{i}{j}" for i in range(n_terms) for j in range(n_terms)) + tuple(f"f{i}" for i in range(n_terms)),
                     cse_block([*K, *f])),
        LoadFunction(f"torsion_field_{n_terms}", f"Phi, dPhi/dy, dPhi/dz of the {n_terms}-term torsion function",
                     ("y", "z", "a", "b", *names), ("phi", "phi_y", "phi_z"),
                     cse_block([phi, sp.diff(phi, y), sp.diff(phi, z)])),
        LoadFunction(f"torsion_area_{n_terms}", f"int Phi dA of the {n_terms}-term torsion function",
                     ("a", "b", *names), ("integral",),
                     cse_block([sp.integrate(sp.expand(phi), (y, -a, a), (z, -b, b))])),
    ]


def section_functions() -> list[LoadFunction]:
    """Everything generated/sections.py holds."""
    E, nu = sp.symbols("E nu", positive=True)
    out = [LoadFunction("lame_constants", "Lame constants (lambda, mu) of an isotropic material", ("E", "nu"),
                        ("lam", "mu"), cse_block(list(lame(E, nu))))]
    for n in range(1, len(TORSION_MONOMIALS) + 1):
        out += torsion_functions(n)
    return out
