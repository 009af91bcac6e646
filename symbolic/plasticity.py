"""J2 plasticity in the Green strain (thesis sec. 2.3.3, Publication II), as the incremental potential of a step.

The thesis splits the Green strain additively, E = E^e + E^p (eq. 2.34), takes the stress from the elastic part,
S = D : (E - E^p) (2.35, D of St. Venant-Kirchhoff), bounds it by Huber-von Mises, sqrt(3 J_2) <= sigma_y (2.36,
J_2 of dev S, 2.37), and lets the plastic strain flow along dev S (2.38) under the Kuhn-Tucker conditions (2.39);
linear isotropic hardening (yield stress sigma_y + H alpha, alpha the equivalent plastic strain) is an option
here (H = 0: the thesis's perfect plasticity).

Over a load or time step from the committed state h_n = (E^p_n, alpha_n), the backward-Euler (radial return)
solution is the stationary point of an incremental potential of E alone (the return written in closed form):

    S_tr = D : (E - E^p_n),   f = |dev S_tr| - sqrt(2/3) (sigma_y + H alpha_n),
    psi_inc(E; h_n) = psi_e(E - E^p_n) - <f>^2 / (2 (2 mu + 2 H / 3)),    <f> = max(f, 0),

because d|dev S_tr|/dE = 2 mu n with n = dev S_tr / |dev S_tr|, so that dpsi_inc/dE = S_tr - 2 mu dgamma n = S,
dgamma = <f> / (2 mu + 2 H / 3), and the plastic strain of the step is E^p_n + dgamma n, alpha_n + sqrt(2/3)
dgamma. Its Hessian is the consistent (algorithmic) tangent, so the pipeline derives it symbolically like any
energy's; psi_inc is C1 (the Hessian jumps where f = 0). At a converged, committed state f <= 0 and psi_inc is
the stored energy psi_e(E - E^p).

Plastic cells (Publication II): equal sub-volumes of an element with E^p constant in each, sampled at the cell's
centre (the composite midpoint rule). The thesis (eq. 2.40) integrates the elastic energy of the total strain
psi_e(E) by Gauss quadrature and only the plastic part, for the plastic strains of the last iteration,

    phi(E; E^p) = psi_e(E - E^p) - psi_e(E) = -E^p : D : E + psi_e(E^p)        (law j2_thesis)

over the cells. The consistent return cannot be split so: its -<f>^2 / (2 (2 mu + 2 H / 3)) cancels the
deviatoric part of psi_e where a point is plastic, and integrated by another rule than psi_e it leaves
deformation modes of negative stiffness (measured: a 27-node brick in bending diverges or turns backwards as
soon as it yields). So the law j2 integrates the whole psi_inc(E; h_n) over the cells, its Gauss term vanishes.

``ramp(x)`` = max(x, 0) and ``step(x)`` its derivative (0 at x = 0) are SymPy functions that the C printer writes
as ``fmax`` and a comparison (symbolic/emit.py). The deviator's norm is taken as sqrt(s : s + (TINY sigma_y)^2):
at s = 0 (a virgin point) the norm's derivatives, up to the cube of its inverse in the Hessian, stay finite where
<f> = 0 multiplies them (TINY = 1e-30: no effect on a deviator above 1e-15 sigma_y, in any units).
"""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from .materials import same
from .mechanics import lame

TINY = sp.Float(1e-30)
HISTORY = ("Ep_11", "Ep_22", "Ep_33", "Ep_12", "Ep_13", "Ep_23", "alpha")  # per point: E^p (symmetric), alpha


class step(sp.Function):
    """The Heaviside step with step(0) = 0; its derivative is taken as 0 (it multiplies terms that vanish where
    it jumps)."""

    def fdiff(self, argindex: int = 1) -> sp.Expr:
        """0 (almost everywhere)."""
        return sp.Integer(0)

    def _numpycode(self, printer) -> str:
        return f"numpy.heaviside({printer._print(self.args[0])}, 0.0)"


class ramp(sp.Function):
    """max(x, 0)."""

    def fdiff(self, argindex: int = 1) -> sp.Expr:
        """step(x)."""
        return step(self.args[0])

    def _numpycode(self, printer) -> str:
        return f"numpy.maximum({printer._print(self.args[0])}, 0.0)"


def plastic_strain(h: dict[str, sp.Expr]) -> sp.Matrix:
    """E^p (3 x 3, symmetric) of the history symbols."""
    return sp.Matrix([[h["Ep_11"], h["Ep_12"], h["Ep_13"]], [h["Ep_12"], h["Ep_22"], h["Ep_23"]],
                      [h["Ep_13"], h["Ep_23"], h["Ep_33"]]])


def elastic_energy(E: sp.Matrix, c: dict[str, sp.Expr]) -> sp.Expr:
    """psi_e = lambda/2 (tr E)^2 + mu E : E (St. Venant-Kirchhoff, thesis eq. 2.19)."""
    lam, mu = lame(c["E"], c["nu"])
    return lam / 2 * E.trace() ** 2 + mu * sum(E[i, j] ** 2 for i in range(3) for j in range(3))


def trial(E: sp.Matrix, c: dict[str, sp.Expr], h: dict[str, sp.Expr]) -> tuple[sp.Matrix, sp.Expr, sp.Expr]:
    """(dev S_tr, |dev S_tr|, f) of the elastic trial state from the committed history (module docstring)."""
    lam, mu = lame(c["E"], c["nu"])
    Ee = E - plastic_strain(h)
    S = lam * Ee.trace() * sp.eye(3) + 2 * mu * Ee
    s = S - S.trace() / 3 * sp.eye(3)
    size = sp.sqrt(sum(s[i, j] ** 2 for i in range(3) for j in range(3)) + (TINY * c["sigma_y"]) ** 2)
    return s, size, size - sp.sqrt(sp.Rational(2, 3)) * (c["sigma_y"] + c["H_iso"] * h["alpha"])


def modulus(c: dict[str, sp.Expr]) -> sp.Expr:
    """2 mu + 2 H / 3: the return's denominator (dgamma = <f> / it)."""
    return 2 * lame(c["E"], c["nu"])[1] + sp.Rational(2, 3) * c["H_iso"]


def plastic_part(E: sp.Matrix, c: dict[str, sp.Expr], h: dict[str, sp.Expr], consistent: bool,
                 name: Callable[[sp.Expr], sp.Expr] = same) -> sp.Expr:
    """What the cells integrate (module docstring): the consistent return's psi_inc(E; h) = psi_e(E - E^p) -
    <f>^2 / (2 (2 mu + 2 H / 3)), or the thesis's phi(E; E^p) = psi_e(E - E^p) - psi_e(E).
    ``name``: the strain's entries and the trial's norm and f as named intermediates (symbolic.materials), so
    that the kernels differentiate a function of a few scalars."""
    E = sp.Matrix(3, 3, lambda i, j: name(E[min(i, j), max(i, j)]) if i <= j else 0)
    E = E + E.T - sp.diag(*[E[i, i] for i in range(3)])
    Ep = plastic_strain(h)
    if not consistent:
        return elastic_energy(E - Ep, c) - elastic_energy(E, c)
    _, size, f = trial(E, c, h)
    f = name(f.xreplace({size: name(size)}))
    return elastic_energy(E - Ep, c) - ramp(f) ** 2 / (2 * modulus(c))


def returned(E: sp.Matrix, c: dict[str, sp.Expr], h: dict[str, sp.Expr]) -> dict[str, sp.Expr]:
    """The history after the radial return from h at the strain E, and the step's plastic work S : dE^p
    (``plastic_work``): E^p + dgamma n, alpha + sqrt(2/3) dgamma."""
    s, size, f = trial(E, c, h)
    dgamma = ramp(f) / modulus(c)
    dEp = dgamma * s / size
    Ep = plastic_strain(h) + dEp
    lam, mu = lame(c["E"], c["nu"])
    Ee = E - Ep
    S = lam * Ee.trace() * sp.eye(3) + 2 * mu * Ee
    new = {"Ep_11": Ep[0, 0], "Ep_22": Ep[1, 1], "Ep_33": Ep[2, 2], "Ep_12": Ep[0, 1], "Ep_13": Ep[0, 2],
           "Ep_23": Ep[1, 2], "alpha": h["alpha"] + sp.sqrt(sp.Rational(2, 3)) * dgamma}
    return new | {"plastic_work": sum(S[i, j] * dEp[i, j] for i in range(3) for j in range(3))}
