"""The flexible pendulum of issue 3, the same model in ancfgen and in Exudyn 1.13: the runs that the
work-precision report times, and benchmarks/pendulum_exudyn.py, which writes docs/benchmarks/pendulum.md.

Model (issue 3): a cable of length L = 1 m, 1 cm x 1 cm, rho = 7850 kg/m^3, E = 2e8 Pa, pinned at node 0
(position held, slope free), released at rest from the horizontal under g = 9.81 m/s^2; h = 1e-3 s,
generalized-alpha (index 3, Arnold & Bruls) with rho_inf = 0.8 in both codes.

- ancfgen: ``cable2d`` with its default options (axial strain biot |r'| - 1, curvature material
  r' x r'' / |r'|^2) and the Gauss orders of Exudyn's ObjectANCFCable2D default (useReducedOrderIntegration = 0:
  "order 9" = 5 points for the axial term, "order 5" = 3 points for bending; ancfgen's own default is 5 and 4),
  ``pin``, ``LoadSet.add_gravity``; ``integrate`` with ``DynamicSettings(newton="modified")`` and ``"full"``,
  tolerances at their defaults (|dq|_inf <= 1e-10 m, |g|_inf <= 1e-11 m) and max_iterations = 25 (Exudyn's
  default; with ancfgen's default of 12 modified Newton runs out of iterations now and then, which rejects the
  step and halves h: shown in a table of its own).
- Exudyn: NodePoint2DSlope1 nodes, ObjectANCFCable2D (massPerLength = rho A, axialStiffness = EA,
  bendingStiffness = EI, useReducedOrderIntegration = 0), MarkerNodePosition + RevoluteJoint2D to ground,
  LoadMassProportional on a MarkerBodyMass per element; ``exu.SolveDynamic`` with the generalized-alpha solver,
  useIndex2Constraints = False (index 3), useNewmark = False, spectralRadius = 0.8, its modified Newton
  (maxIterations = 25, its default), EigenSparse, and the Newton criterion on the increment (newton.residualMode = 1, absoluteTolerance = 1e-10
  on the L2 norm of the coordinate increment, relativeTolerance = 1e-14, i.e. off) -- comparable to ancfgen's.
  Exudyn's default criterion (residualMode = 0: the L2 norm of the unscaled residual, relative 1e-8 to the
  first one, absolute 1e-10) is run once per size as a second table: it cannot be met at fine meshes.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ancfgen.bench.common import eii, exu
from ancfgen.model.element import ElementType
from ancfgen.model.mesh import Material, Section
from ancfgen.solvers.dynamics import DynamicSettings, integrate
from ancfgen.study import models
from ancfgen.study.models import GRAVITY

LENGTH = 1.0
H = 1e-3
RHO_INF = 0.8
QUADRATURE = {"axial": 5, "bending": 3}  # = Exudyn's ObjectANCFCable2D, useReducedOrderIntegration = 0
TOL = 1e-10  # ancfgen tol_increment (default) and Exudyn absoluteTolerance on the increment
MAX_ITERATIONS = 25  # both codes (Exudyn's default; ancfgen's default 12 lets modified Newton run out, see the doc)


@dataclass(frozen=True)
class Pendulum:
    """A pendulum's data: Young's modulus E, the side of its square section, its density rho."""

    name: str
    E: float
    side: float  # square section
    rho: float

    @property
    def area(self) -> float:
        """A = side^2."""
        return self.side ** 2

    @property
    def rhoA(self) -> float:
        """Mass per length rho A."""
        return self.rho * self.area

    @property
    def EA(self) -> float:
        """Axial stiffness E A."""
        return self.E * self.area

    @property
    def EI(self) -> float:
        """Bending stiffness E side^4 / 12."""
        return self.E * self.side ** 4 / 12


SOFT = Pendulum("flexible pendulum", 2e8, 0.01, 7850.0)
STIFF = Pendulum("stiff pendulum", 2.1e10, 0.05, 10.0 / 0.05 ** 2)  # rho A = 10 kg/m


@dataclass
class Run:
    """One run of either code: completed, wall time of the integration and of the model's construction, the
    tip at the end, the time reached, steps, Newton iterations, factorizations, a note."""

    ok: bool
    seconds: float
    build: float
    tip: np.ndarray
    t: float
    steps: int
    iterations: int
    factorizations: int
    note: str = ""
    most_iterations: int = 0  # largest iteration count of a step, when recorded


# ---- ancfgen --------------------------------------------------------------------------------------------------
def ancfgen_run(p: Pendulum, n: int, t_end: float, h: float = H, newton: str = "modified", tol: float = TOL,
                quadrature: dict | None = QUADRATURE, max_iterations: int = MAX_ITERATIONS,
                record: bool = False) -> Run:
    """``record``: also note the largest iteration count of a step (a Python call per step: not for timing)."""
    t0 = time.perf_counter()
    mesh, asm, loads, cs = models.pendulum(ElementType("cable2d", quadrature=quadrature), n,
                                           Material(p.E, 0.0, p.rho), Section("rectangle", p.side, p.side), LENGTH)
    settings = DynamicSettings(t_end=t_end, h=h, rho_inf=RHO_INF, newton=newton, tol_increment=tol,
                               max_iterations=max_iterations)
    most = [0]

    def count(state, info):
        most[0] = max(most[0], info["iterations"])

    t1 = time.perf_counter()
    r = integrate(asm, loads, cs, settings, record=count if record else None)
    t2 = time.perf_counter()
    tip = r.state.q[[mesh.dof(n, "r", 0), mesh.dof(n, "r", 1)]].copy()
    note = "" if r.converged else r.message
    if r.rejected_steps:
        note = f"{r.rejected_steps} rejected step(s) " + note
    return Run(r.converged, t2 - t1, t1 - t0, tip, r.state.t, r.steps, r.newton_iterations, r.factorizations,
               note.strip(), most[0])


# ---- Exudyn ---------------------------------------------------------------------------------------------------
def exudyn_run(p: Pendulum, n: int, t_end: float, h: float = H, criterion: str = "increment",
               tol: float = TOL, budget: float | None = None, dense: bool = False) -> Run:
    """``budget``: stop the run (from a pre-step user function) after that many seconds of wall time."""
    t0 = time.perf_counter()
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    nodes = [mbs.AddNode(eii.NodePoint2DSlope1(referenceCoordinates=[LENGTH * i / n, 0.0, 1.0, 0.0]))
             for i in range(n + 1)]
    for i in range(n):
        body = mbs.AddObject(eii.ObjectANCFCable2D(
            nodeNumbers=[nodes[i], nodes[i + 1]], length=LENGTH / n, massPerLength=p.rhoA,
            axialStiffness=p.EA, bendingStiffness=p.EI, useReducedOrderIntegration=0))
        marker = mbs.AddMarker(eii.MarkerBodyMass(bodyNumber=body))
        mbs.AddLoad(eii.LoadMassProportional(markerNumber=marker, loadVector=[0.0, -GRAVITY, 0.0]))
    ground = mbs.AddObject(eii.ObjectGround())
    m_ground = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0]))
    m_node = mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=nodes[0]))
    mbs.AddObject(eii.RevoluteJoint2D(markerNumbers=[m_ground, m_node]))
    mbs.Assemble()
    ss = exudyn_settings(t_end, h, criterion, tol, dense)
    t1: float  # the start of the solve (set just before it)
    if budget is not None:
        mbs.SetPreStepUserFunction(lambda mbs, t: time.perf_counter() - t1 < budget)
    t1 = time.perf_counter()
    ok, note = True, ""
    try:
        ok = bool(exu.SolveDynamic(mbs, ss, storeSolver=True))
    except exu.SolverError as err:
        ok, note = False, f"SolverError: {err}"
    t2 = time.perf_counter()
    if ok and budget is not None and t2 - t1 >= budget:
        note = f"stopped by the benchmark after {budget:g} s of wall time"
    solver = mbs.sys["dynamicSolver"]
    tip = np.array(mbs.GetNodeOutput(nodes[-1], exu.OutputVariableType.Position)[:2])
    return Run(ok, t2 - t1, t1 - t0, tip, float(mbs.systemData.GetTime()), solver.it.currentStepIndex - 1,
               solver.it.newtonStepsCount, solver.it.newtonJacobiCount, note)


def exudyn_settings(t_end: float, h: float, criterion: str, tol: float, dense: bool = False):
    """Exudyn's simulation settings matching ancfgen's run: generalized-alpha at RHO_INF, step h, the Newton
    criterion and tolerance, one thread, no output files."""
    ss = exu.SimulationSettings()
    ss.solution.file.write = False
    ss.solution.sensors.active = False
    ss.linearSolver.solverType = exu.LinearSolverType.EXUdense if dense else exu.LinearSolverType.EigenSparse
    ss.parallel.numberOfThreads = 1
    ti = ss.timeIntegration
    ti.endTime = t_end
    ti.numberOfSteps = round(t_end / h)
    ti.verboseMode = 0
    ti.adaptiveStep = True  # cut the step on Newton failure, as ancfgen does
    ga = ti.generalizedAlpha
    ga.spectralRadius = RHO_INF
    ga.useIndex2Constraints = False  # index 3
    ga.useNewmark = False
    ga.computeInitialAccelerations = True
    nw = ti.newton
    nw.useModifiedNewton = True
    nw.maxIterations = MAX_ITERATIONS
    if criterion == "increment":  # L2 norm of the coordinate increment <= absoluteTolerance
        nw.residualMode = 1
        nw.absoluteTolerance = tol
        nw.relativeTolerance = 1e-14
    elif criterion == "residual":  # Exudyn's defaults: unscaled residual, relative to the first one
        nw.residualMode = 0
        nw.relativeTolerance = 1e-8
        nw.absoluteTolerance = 1e-10
    else:
        raise ValueError(criterion)
    return ss
