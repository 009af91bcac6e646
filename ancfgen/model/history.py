"""The state of a path-dependent law at its points (plastic cells): committed, trial and restored.

A path-dependent law (J2 plasticity: ancfgen.symbolic.plasticity) adds the term "plastic" to its element, whose
last ``n_history`` point parameters are the state h_n of each point (E^p, alpha) -- the kernels read it, they
never write it. Over a load or time step the kernels evaluate the step's incremental potential from the
committed h_n (its Hessian: the consistent tangent); the solver calls

- ``commit(e)`` once the step has converged: the returned state at e (ElementType.update) becomes h_n, and the
  step's plastic work, sum over points of w dV S : dE^p, is added to ``plastic_work``;
- ``iterate(e)`` after every Newton iteration when the law says so (the thesis's update, ``iterates``): the
  kernels then see the state returned from h_n at the current e, with the elastic tangent;
- ``restore()`` when a step is cut: the kernels see h_n again.

Nothing is written during a force evaluation. ``save`` and ``load`` write and read the committed state (the
results' history.npz; a restart).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ancfgen.model.element import ElementType


class History:
    """The committed state of term ``index`` of an element over a mesh's elements and points."""

    def __init__(self, element: ElementType, index: int, dofs: np.ndarray, params: np.ndarray, pp: np.ndarray):
        """``pp``: the term's point parameters (n_el, n_points, n_p), shared with the assembly's kernel calls."""
        term = element.terms[index]
        self.element, self.index, self.term = element, index, term
        self.dofs, self.params, self.pp = dofs, params, pp
        self.n = term.n_history
        self.names = term.update[: self.n]
        self.iterates = term.iterate
        self.committed = np.array(pp[..., -self.n:])  # the virgin state: zeros from the setup
        self.plastic_work = 0.0

    @classmethod
    def of(cls, element: ElementType, dofs: np.ndarray, params: np.ndarray, pp: tuple[np.ndarray, ...]
           ) -> History | None:
        """The history of the element's path-dependent term, or None for a path-independent law."""
        index = next((k for k, t in enumerate(element.terms) if t.n_history), None)
        return None if index is None else cls(element, index, dofs, params, pp[index])

    def returned(self, e: np.ndarray) -> np.ndarray:
        """(n_el, n_points, len(update)): the state returned from the committed one at e, then the extras."""
        saved = np.array(self.pp[..., -self.n:])
        self.pp[..., -self.n:] = self.committed
        try:
            return self.element.update(self.index, self.dofs, e, self.params, self.pp)
        finally:
            self.pp[..., -self.n:] = saved

    def work(self, out: np.ndarray) -> float:
        """sum over points of w dV (S : dE^p) of an ``returned`` array."""
        names = self.term.update
        return float(np.einsum("p,ep,ep->", self.term.weights, out[..., names.index("plastic_work")],
                               out[..., names.index("volume")]))

    def commit(self, e: np.ndarray) -> None:
        """The converged step's state becomes the committed one; its plastic work is booked."""
        out = self.returned(e)
        self.committed = np.ascontiguousarray(out[..., : self.n])
        self.pp[..., -self.n:] = self.committed
        self.plastic_work += self.work(out)

    def iterate(self, e: np.ndarray) -> None:
        """The kernels see the state returned from the committed one at e (the thesis's update)."""
        self.pp[..., -self.n:] = self.returned(e)[..., : self.n]

    def restore(self) -> None:
        """The kernels see the committed state again (a cut step)."""
        self.pp[..., -self.n:] = self.committed

    def plastic_points(self, tol: float = 0.0) -> np.ndarray:
        """(n_el, n_points) bool: the points whose committed equivalent plastic strain exceeds ``tol``."""
        return self.committed[..., self.names.index("alpha")] > tol

    def save(self, path: Path) -> None:
        """The committed state (n_el, n_points, n) with its names and the plastic work so far, as .npz."""
        np.savez(path, state=self.committed, names=np.array(self.names), plastic_work=self.plastic_work)

    def load(self, path: Path) -> None:
        """Continue from a ``save``d state (a restart); ValueError when it is not this history's."""
        with np.load(path) as saved:
            names, state = [str(n) for n in saved["names"]], saved["state"]
            if names != list(self.names) or state.shape != self.committed.shape:
                raise ValueError(f"{path}: a saved state of {names}, shape {list(state.shape)}; this model's is "
                                 f"{list(self.names)}, shape {list(self.committed.shape)}")
            self.committed = np.ascontiguousarray(state, dtype=float)
            self.plastic_work = float(saved["plastic_work"])
        self.pp[..., -self.n:] = self.committed
