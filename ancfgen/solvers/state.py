"""What every time-stepping scheme of ancfgen.solvers shares: the state of a dynamic run and a step's failure."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class State:
    """The state at time t on all DOFs: coordinates q, velocities v, accelerations qdd, the algorithmic
    acceleration a of generalized-alpha (the energy-momentum scheme: a = qdd), and the multipliers lambda of the
    constraints."""

    t: float
    q: np.ndarray  # all DOFs
    v: np.ndarray
    qdd: np.ndarray
    a: np.ndarray
    lam: np.ndarray


class StepFailed(Exception):
    """A step whose Newton iteration did not converge (the message says how); the caller cuts the step."""
