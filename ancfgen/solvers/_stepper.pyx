# cython: language_level=3, boundscheck=False, wraparound=False, initializedcheck=False, cdivision=True
"""Compiled generalized-alpha step: the whole Newton iteration of one time step in C.

Calls the generated element kernels through their batch entry points (the ABI of ancfgen/kernels/ancfgen_abi.h) and the constraint kernels through
their addresses, assembles the scaled iteration matrix straight into LAPACK band storage (unknowns permuted
by reverse Cuthill-McKee so that multipliers sit next to their coordinates), and factors it with dgbtrf
(partial pivoting copes with the saddle point's zero diagonal). The formulas are those of
ancfgen.solvers.dynamics (module docstring); ancfgen.solvers.dynamics.Integrator.step is the reference implementation.
"""

from libc.math cimport fabs, isfinite
from libc.stdlib cimport free, malloc
from libc.string cimport memcpy, memset
from scipy.linalg.cython_lapack cimport dgbtrf, dgbtrs

import numpy as np

cdef extern from "ancfgen_abi.h" nogil:
    ctypedef struct ancfgen_batch:
        int n_el
        const int* dofs
        const double* c
        const int* np
        const double* const* tab
        const double* const* w
        const double* const* pp
        const int* rdofs
        const int* kmap
    ctypedef void (*ancfgen_batch_eval)(const ancfgen_batch* b, const double* e, double* Q, double* Kv,
                                        double* energy) noexcept nogil
    ctypedef void (*ancfgen_batch_dg)(const ancfgen_batch* b, const double* e0, const double* e1,
                                      double* Q, double* Kv) noexcept nogil
    ctypedef void (*ancfgen_constraint)(int n, const int* dofs, const double* e, const double* c,
                                        const double* lam, double* g, double* G, double* H) noexcept nogil


cdef struct Terms:
    int n
    int* np
    const double** tab
    const double** w
    const double** pp


cdef struct ElementGroup:
    ancfgen_batch batch
    ancfgen_batch_eval fn
    Terms terms
    ancfgen_batch dg_batch  # the energy-momentum scheme's discrete gradient (dg_fn NULL: none)
    ancfgen_batch_dg dg_fn
    Terms dg_terms


cdef int _terms(Terms* t, list tables, list weights, list pps) except -1:
    """Point the term arrays of a batch at the (kept alive) NumPy tables, weights and point parameters."""
    cdef double[:, :, ::1] d3
    cdef double[::1] d1
    cdef int k
    t.n = len(tables)
    t.np = <int*>malloc(max(t.n, 1) * sizeof(int))
    t.tab = <const double**>malloc(max(t.n, 1) * sizeof(double*))
    t.w = <const double**>malloc(max(t.n, 1) * sizeof(double*))
    t.pp = <const double**>malloc(max(t.n, 1) * sizeof(double*))
    for k in range(t.n):
        d3 = tables[k]
        t.np[k] = d3.shape[0]
        t.tab[k] = &d3[0, 0, 0]
        d1 = weights[k]
        t.w[k] = &d1[0]
        d3 = pps[k]
        t.pp[k] = &d3[0, 0, 0]
    return 0


cdef void _free_terms(Terms* t) noexcept:
    free(t.np)
    free(t.tab)
    free(t.w)
    free(t.pp)


cdef struct ConstraintGroup:
    ancfgen_constraint fn
    int n, n_q, n_g
    const int* dofs      # (n, n_q) full DOFs
    const double* c      # (n, n_c) parameters, updated by Python between steps
    const int* rows      # (n, n_g) global constraint rows
    const int* qfree     # (n, n_q) reduced index of each DOF or -1
    const int* gband     # (n, n_g, n_q) band index of G[row, col] or -1
    const int* gtband    # (n, n_g, n_q) band index of G^T[col, row] or -1
    const int* hband     # (n, n_q, n_q) band index of H or -1
    double* g
    double* G
    double* H
    double* lam
    double* g0          # (n, n_g) energy-momentum: g(q_n, t_n+1)
    double* Gm          # (n, n_g, n_q) energy-momentum: G(q_m), then its discrete gradient


cdef class Stepper:
    cdef int n, m, N, nnz, kl, ku, ldab, n_groups, n_cgroups, max_iterations, modified, factored, em, n_all
    cdef double am, af, beta, gamma, tol_inc, tol_con, contraction, singular_pivot, h_factored
    cdef const double* dof_scale  # size of each free coordinate (convergence test |dq_i| / size_i)
    cdef const double* row_scale  # size of each constraint residual
    cdef ElementGroup* groups
    cdef ConstraintGroup* cgroups
    cdef const int* free_dofs
    cdef const int* indptr
    cdef const int* indices
    cdef const double* Mv
    cdef const double* Dv
    cdef const int* kband
    cdef const int* perm
    cdef const double* F
    cdef double* Q
    cdef double* Kv
    cdef double* AB
    cdef double* rhs
    cdef double* x
    cdef int* ipiv
    cdef double* xs  # energy-momentum: the step x = q_n+1 - q_n and the midpoint q_m (all DOFs)
    cdef double* qm
    cdef object keep
    cdef public long factorizations

    def __cinit__(self):
        self.groups = NULL
        self.cgroups = NULL
        self.Q = self.Kv = self.AB = self.rhs = self.x = self.xs = self.qm = NULL
        self.ipiv = NULL

    def __init__(self, dict p):
        """p: see ancfgen.solvers.dynamics.CompiledStepper, which builds every array (and keeps them alive)."""
        self.keep = p
        cdef int[::1] free_dofs = p["free"]
        cdef int[::1] indptr = p["indptr"]
        cdef int[::1] indices = p["indices"]
        cdef double[::1] Mv = p["Mv"]
        cdef double[::1] Dv = p["Dv"]
        cdef int[::1] kband = p["kband"]
        cdef int[::1] perm = p["perm"]
        cdef double[::1] F = p["F"]
        self.n, self.m = p["n"], p["m"]
        self.N = self.n + self.m
        self.nnz = len(p["indices"])
        self.kl = self.ku = p["bandwidth"]
        self.ldab = 2 * self.kl + self.ku + 1
        self.free_dofs = &free_dofs[0] if self.n else NULL
        self.indptr = &indptr[0]
        self.indices = &indices[0] if self.nnz else NULL
        self.Mv = &Mv[0] if self.nnz else NULL
        self.Dv = &Dv[0] if self.nnz else NULL
        self.kband = &kband[0] if self.nnz else NULL
        self.perm = &perm[0]
        self.F = &F[0] if self.n else NULL
        self.am, self.af, self.beta, self.gamma = p["alpha_m"], p["alpha_f"], p["beta"], p["gamma"]
        self.tol_inc, self.tol_con = p["tol_increment"], p["tol_constraint"]
        cdef double[::1] dof_scale = p["dof_scale"]
        cdef double[::1] row_scale = p["row_scale"]
        self.dof_scale = &dof_scale[0] if self.n else NULL
        self.row_scale = &row_scale[0] if self.m else NULL
        self.max_iterations, self.modified = p["max_iterations"], p["modified"]
        self.contraction, self.singular_pivot = p["contraction"], p["singular_pivot"]
        self.factored = 0
        self.factorizations = 0
        self.em, self.n_all = p["energy_momentum"], p["n_all"]
        self.xs = <double*>malloc(max(self.n_all, 1) * sizeof(double))
        self.qm = <double*>malloc(max(self.n_all, 1) * sizeof(double))
        self.Q = <double*>malloc(max(self.n, 1) * sizeof(double))
        self.Kv = <double*>malloc(max(self.nnz, 1) * sizeof(double))
        self.AB = <double*>malloc(self.ldab * max(self.N, 1) * sizeof(double))
        self.rhs = <double*>malloc(max(self.N, 1) * sizeof(double))
        self.x = <double*>malloc(max(self.N, 1) * sizeof(double))
        self.ipiv = <int*>malloc(max(self.N, 1) * sizeof(int))
        cdef int k
        cdef ElementGroup* eg
        groups = p["elements"]
        self.n_groups = len(groups)
        self.groups = <ElementGroup*>malloc(max(self.n_groups, 1) * sizeof(ElementGroup))
        memset(self.groups, 0, max(self.n_groups, 1) * sizeof(ElementGroup))
        cdef int[:, ::1] i2
        cdef double[:, ::1] d2
        for k, gp in enumerate(groups):
            eg = &self.groups[k]
            eg.fn = <ancfgen_batch_eval><size_t>gp["address"]
            _terms(&eg.terms, gp["tables"], gp["weights"], gp["pp"])
            i2 = gp["dofs"]
            eg.batch.n_el = i2.shape[0]
            eg.batch.dofs = &i2[0, 0]
            d2 = gp["params"]
            eg.batch.c = &d2[0, 0]
            i2 = gp["rdofs"]
            eg.batch.rdofs = &i2[0, 0]
            i2 = gp["kmap"]
            eg.batch.kmap = &i2[0, 0]
            eg.batch.np = eg.terms.np
            eg.batch.tab = eg.terms.tab
            eg.batch.w = eg.terms.w
            eg.batch.pp = eg.terms.pp
            dg = gp.get("dg")
            eg.dg_fn = NULL
            if dg is not None:  # the same elements, through the quadrature kernels' terms
                eg.dg_fn = <ancfgen_batch_dg><size_t>dg["address"]
                _terms(&eg.dg_terms, dg["tables"], dg["weights"], dg["pp"])
                eg.dg_batch = eg.batch
                eg.dg_batch.np = eg.dg_terms.np
                eg.dg_batch.tab = eg.dg_terms.tab
                eg.dg_batch.w = eg.dg_terms.w
                eg.dg_batch.pp = eg.dg_terms.pp
        cgroups = p["constraints"]
        self.n_cgroups = len(cgroups)
        self.cgroups = <ConstraintGroup*>malloc(max(self.n_cgroups, 1) * sizeof(ConstraintGroup))
        cdef ConstraintGroup* cg
        cdef int[:, ::1] ci
        cdef double[:, ::1] cd
        for k, gp in enumerate(cgroups):
            cg = &self.cgroups[k]
            cg.fn = <ancfgen_constraint><size_t>gp["address"]
            ci = gp["dofs"]
            cg.n, cg.n_q = ci.shape[0], ci.shape[1]
            cg.dofs = &ci[0, 0]
            cd = gp["c"]
            cg.c = &cd[0, 0]
            ci = gp["rows"]
            cg.n_g = ci.shape[1]
            cg.rows = &ci[0, 0]
            ci = gp["qfree"]
            cg.qfree = &ci[0, 0]
            ci = gp["gband"]
            cg.gband = &ci[0, 0]
            ci = gp["gtband"]
            cg.gtband = &ci[0, 0]
            ci = gp["hband"]
            cg.hband = &ci[0, 0]
            cd = gp["g"]
            cg.g = &cd[0, 0]
            cd = gp["G"]
            cg.G = &cd[0, 0]
            cd = gp["H"]
            cg.H = &cd[0, 0]
            cd = gp["lam"]
            cg.lam = &cd[0, 0]
            cd = gp["g0"]
            cg.g0 = &cd[0, 0]
            cd = gp["Gm"]
            cg.Gm = &cd[0, 0]

    def __dealloc__(self):
        cdef int k
        if self.groups != NULL:
            for k in range(self.n_groups):
                _free_terms(&self.groups[k].terms)
                if self.groups[k].dg_fn != NULL:
                    _free_terms(&self.groups[k].dg_terms)
            free(self.groups)
        free(self.xs)
        free(self.qm)
        free(self.cgroups)
        free(self.Q)
        free(self.Kv)
        free(self.AB)
        free(self.rhs)
        free(self.x)
        free(self.ipiv)

    def set_modified(self, int modified):
        """Modified Newton (reuse the factorization) or full Newton (a fresh tangent every iteration)."""
        self.modified = modified

    def invalidate(self):
        """Forget the factorization (after a rejected step or a change of h)."""
        self.factored = 0

    def step(self, double h, double[::1] q, double[::1] v, double[::1] qdd, double[::1] a, double[::1] lam,
             double[::1] q_n, double[::1] v_n, double[::1] qdd_n, double[::1] a_n):
        """One step from (q_n, v_n, qdd_n, a_n) into (q, v, qdd, a, lam; lam holds the previous multipliers on
        entry). Returns the Newton iterations (> 0), or -1 (no convergence), -2 (singular), -3 (non-finite)."""
        cdef int status
        if q.shape[0] != self.n_all:
            raise ValueError(f"step: expected {self.n_all} coordinates, got {q.shape[0]}")
        with nogil:
            if self.em:
                status = self._step_em(h, &q[0], &v[0], &qdd[0], &a[0], &lam[0] if self.m else NULL,
                                       &q_n[0], &v_n[0], &qdd_n[0])
            else:
                status = self._step(h, &q[0], &v[0], &qdd[0], &a[0], &lam[0] if self.m else NULL,
                                    &q_n[0], &v_n[0], &qdd_n[0], &a_n[0], q.shape[0])
        return status

    cdef int _constraints(self, const double* q, const double* lam, int with_jacobian) noexcept nogil:
        cdef int k, i, j
        cdef ConstraintGroup* cg
        for k in range(self.n_cgroups):
            cg = &self.cgroups[k]
            if lam != NULL:
                for i in range(cg.n * cg.n_g):
                    cg.lam[i] = lam[cg.rows[i]]
            cg.fn(cg.n, cg.dofs, q, cg.c, cg.lam if lam != NULL else NULL, cg.g,
                  cg.G if with_jacobian else NULL, cg.H if lam != NULL else NULL)
        return 0

    cdef int _factor(self) noexcept nogil:
        """dgbtrf of the assembled AB and the pivot check: 0, or -2 (singular; the factorization is dropped)."""
        cdef int N = self.N, info, j
        cdef double acc, dmin = 1e300, dmax = 0.0
        dgbtrf(&N, &N, &self.kl, &self.ku, self.AB, &self.ldab, self.ipiv, &info)
        self.factorizations += 1
        if info != 0:
            self.factored = 0
            return -2
        for j in range(N):
            acc = fabs(self.AB[self.kl + self.ku + j * self.ldab])
            dmin = acc if acc < dmin else dmin
            dmax = acc if acc > dmax else dmax
        if dmin <= self.singular_pivot * dmax:
            self.factored = 0
            return -2
        self.factored = 1
        return 0

    cdef int _step_em(self, double h, double* q, double* v, double* qdd, double* a, double* lam,
                      const double* q_n, const double* v_n, const double* qdd_n) noexcept nogil:
        """One step of the energy-momentum scheme, whose reference is ancfgen.solvers.energy_momentum
        (EnergyMomentumStep.step, same formulas): Newton on the step x = q_n+1 - q_n and mu = lambda h^2 / 2, the
        strain energy's discrete gradient from the groups' dg kernels, the configuration-dependent loads at the
        midpoint (F: at t_n + h/2, the constraints' parameters at t_n+1, both set by the caller)."""
        cdef int n = self.n, m = self.m, N = self.N, n_all = self.n_all, it, i, j, k, r, row, d, nrhs = 1, info
        cdef int refactor
        cdef double b = 2.0 / (h * h), hh = 0.25 * h * h, size, previous = 1e300, viol, acc, defect, norm2, scale
        cdef double resolved, blend
        cdef char trans = b'N'
        cdef ConstraintGroup* cg
        cdef ElementGroup* eg
        cdef double* x = self.xs
        cdef double* qm = self.qm
        for i in range(n_all):  # predictor
            x[i] = h * v_n[i] + 0.5 * h * h * qdd_n[i]
        for k in range(self.n_cgroups):  # g(q_n) at t_n+1, once per step
            cg = &self.cgroups[k]
            cg.fn(cg.n, cg.dofs, q_n, cg.c, NULL, cg.g0, NULL, NULL)
        for it in range(1, self.max_iterations + 1):
            refactor = (not self.modified) or (not self.factored) or self.h_factored != h
            for i in range(n_all):
                q[i] = q_n[i] + x[i]
                qm[i] = q_n[i] + 0.5 * x[i]
                v[i] = 2.0 * x[i] / h - v_n[i]
            memset(self.Q, 0, n * sizeof(double))
            if refactor:
                memset(self.Kv, 0, self.nnz * sizeof(double))
            for k in range(self.n_groups):  # configuration-dependent loads, at the midpoint (d/dq_n+1: half theirs)
                eg = &self.groups[k]
                if eg.dg_fn == NULL:
                    eg.fn(&eg.batch, qm, self.Q, self.Kv if refactor else NULL, NULL)
            if refactor:
                for k in range(self.nnz):
                    self.Kv[k] *= 0.5
            for k in range(self.n_groups):  # the strain energy's discrete gradient and its derivative by q_n+1
                eg = &self.groups[k]
                if eg.dg_fn != NULL:
                    eg.dg_fn(&eg.dg_batch, q_n, q, self.Q, self.Kv if refactor else NULL)
            for k in range(self.n_cgroups):  # G(q_m) and its H(lambda) (g there is scratch), then g and G at q
                cg = &self.cgroups[k]
                if m:
                    for i in range(cg.n * cg.n_g):
                        cg.lam[i] = lam[cg.rows[i]]
                cg.fn(cg.n, cg.dofs, qm, cg.c, cg.lam if refactor else NULL, cg.g, cg.Gm, cg.H if refactor else NULL)
                cg.fn(cg.n, cg.dofs, q, cg.c, NULL, cg.g, cg.G, NULL)
            if refactor:  # [M + h^2/4 (K + H) + h/2 D, G(q_m)^T; G(q), 0]
                memset(self.AB, 0, self.ldab * N * sizeof(double))
                for k in range(self.nnz):  # Kv: d(Q_dg - F(q_m))/dq_n+1
                    self.AB[self.kband[k]] += self.Mv[k] + 0.5 * h * h * self.Kv[k] + 0.5 * h * self.Dv[k]
                for k in range(self.n_cgroups):
                    cg = &self.cgroups[k]
                    for i in range(cg.n * cg.n_g * cg.n_q):
                        if cg.gband[i] >= 0:
                            self.AB[cg.gband[i]] += cg.G[i]
                            self.AB[cg.gtband[i]] += cg.Gm[i]
                    for i in range(cg.n * cg.n_q * cg.n_q):
                        if cg.hband[i] >= 0:
                            self.AB[cg.hband[i]] += hh * cg.H[i]
                if self._factor() != 0:
                    return -2
                self.h_factored = h
            for k in range(self.n_cgroups):  # G(q_m) -> the discrete gradient of g, row by row (blended as dg's)
                cg = &self.cgroups[k]
                for i in range(cg.n):
                    for r in range(cg.n_g):
                        row = i * cg.n_g + r
                        defect, norm2 = cg.g[row] - cg.g0[row], 0.0
                        scale = fabs(cg.g[row]) + fabs(cg.g0[row])
                        for j in range(cg.n_q):
                            d = cg.dofs[i * cg.n_q + j]
                            defect -= cg.Gm[row * cg.n_q + j] * x[d]
                            norm2 += x[d] * x[d]
                            scale += fabs(cg.Gm[row * cg.n_q + j]) * (2.0 * fabs(qm[d]) + fabs(x[d]))
                        resolved = fabs(defect) / (2.220446049250313e-16 * scale + 1e-300)
                        blend = 0.0 if resolved <= 16.0 else 1.0 if resolved >= 256.0 else (resolved - 16.0) / 240.0
                        if blend > 0.0 and norm2 > 0.0:
                            for j in range(cg.n_q):
                                cg.Gm[row * cg.n_q + j] += blend * defect / norm2 * x[cg.dofs[i * cg.n_q + j]]
            # r1 = M (v - v_n)/h + D (v + v_n)/2 + Q_dg - F + G_dg^T lam ; r2 = g(q)   (rhs = -(r1 / b, r2), permuted)
            for i in range(n):
                acc = 0.0
                for k in range(self.indptr[i], self.indptr[i + 1]):
                    j = self.free_dofs[self.indices[k]]
                    acc += self.Mv[k] * (v[j] - v_n[j]) / h + self.Dv[k] * 0.5 * (v[j] + v_n[j])
                self.x[i] = acc + self.Q[i] - self.F[i]
            for k in range(self.n_cgroups):
                cg = &self.cgroups[k]
                for i in range(cg.n):
                    for r in range(cg.n_g):
                        row = i * cg.n_g + r
                        self.x[n + cg.rows[row]] = cg.g[row]
                        for j in range(cg.n_q):
                            if cg.qfree[i * cg.n_q + j] >= 0:
                                self.x[cg.qfree[i * cg.n_q + j]] += cg.Gm[row * cg.n_q + j] * lam[cg.rows[row]]
            for i in range(N):
                acc = -self.x[i] / b if i < n else -self.x[i]
                if not isfinite(acc):
                    return -3
                self.rhs[self.perm[i]] = acc
            dgbtrs(&trans, &N, &self.kl, &self.ku, &nrhs, self.AB, &self.ldab, self.ipiv, self.rhs, &N, &info)
            size = 0.0
            for i in range(n):
                acc = self.rhs[self.perm[i]]
                if not isfinite(acc):
                    return -3
                x[self.free_dofs[i]] += acc
                acc = fabs(acc) / self.dof_scale[i]
                size = acc if acc > size else size
            for i in range(m):
                lam[i] += b * self.rhs[self.perm[n + i]]
            if size <= self.tol_inc:
                for i in range(n_all):
                    q[i] = q_n[i] + x[i]
                viol = 0.0
                if m:
                    self._constraints(q, NULL, 0)
                    for k in range(self.n_cgroups):
                        cg = &self.cgroups[k]
                        for i in range(cg.n * cg.n_g):
                            acc = fabs(cg.g[i]) / self.row_scale[cg.rows[i]]
                            viol = acc if acc > viol else viol
                if viol <= self.tol_con:
                    for i in range(n_all):
                        v[i] = 2.0 * x[i] / h - v_n[i]
                        qdd[i] = (v[i] - v_n[i]) / h  # the step's mean acceleration
                        a[i] = qdd[i]
                    return it
            if self.modified and size > self.contraction * previous:
                self.factored = 0
            elif size > 1e3 * previous and it > 2:
                self.factored = 0
                return -1
            previous = size
        self.factored = 0
        return -1

    cdef int _step(self, double h, double* q, double* v, double* qdd, double* a, double* lam,
                   const double* q_n, const double* v_n, const double* qdd_n, const double* a_n,
                   int n_all) noexcept nogil:
        cdef int n = self.n, m = self.m, N = self.N, it, i, j, k, r, info, nrhs = 1, refactor
        cdef double am = self.am, af = self.af, beta = self.beta, gamma = self.gamma
        cdef double bp = (1 - am) / (beta * h * h * (1 - af)), gp = gamma / (beta * h), size, previous = 1e300, viol, acc
        cdef char trans = b'N'
        cdef ConstraintGroup* cg
        # predictor (qdd_{n+1} = 0) on all DOFs; fixed DOFs have zero velocity and acceleration
        for i in range(n_all):
            a[i] = (af * qdd_n[i] - am * a_n[i]) / (1 - am)
            q[i] = q_n[i] + h * v_n[i] + h * h * ((0.5 - beta) * a_n[i] + beta * a[i])
            v[i] = v_n[i] + h * ((1 - gamma) * a_n[i] + gamma * a[i])
            qdd[i] = 0.0
        for it in range(1, self.max_iterations + 1):
            refactor = (not self.modified) or (not self.factored) or self.h_factored != h
            memset(self.Q, 0, n * sizeof(double))
            if refactor:
                memset(self.Kv, 0, self.nnz * sizeof(double))
            for k in range(self.n_groups):
                self.groups[k].fn(&self.groups[k].batch, q, self.Q, self.Kv if refactor else NULL, NULL)
            self._constraints(q, lam, 1)
            # r1 = (M qdd + Q - F + G^T lam) / bp ; r2 = g   (rhs = -r, permuted)
            for i in range(n):
                acc = 0.0
                for k in range(self.indptr[i], self.indptr[i + 1]):
                    j = self.free_dofs[self.indices[k]]
                    acc += self.Mv[k] * qdd[j] + self.Dv[k] * v[j]
                self.x[i] = acc + self.Q[i] - self.F[i]
            for k in range(self.n_cgroups):
                cg = &self.cgroups[k]
                for i in range(cg.n):
                    for r in range(cg.n_g):
                        self.x[n + cg.rows[i * cg.n_g + r]] = cg.g[i * cg.n_g + r]
                        for j in range(cg.n_q):
                            if cg.qfree[i * cg.n_q + j] >= 0:
                                self.x[cg.qfree[i * cg.n_q + j]] += (
                                    cg.G[(i * cg.n_g + r) * cg.n_q + j] * lam[cg.rows[i * cg.n_g + r]])
            for i in range(N):
                acc = -self.x[i] / bp if i < n else -self.x[i]
                if not isfinite(acc):
                    return -3
                self.rhs[self.perm[i]] = acc
            if refactor:
                memset(self.AB, 0, self.ldab * N * sizeof(double))
                for k in range(self.nnz):
                    self.AB[self.kband[k]] += self.Mv[k] + (self.Kv[k] + gp * self.Dv[k]) / bp
                for k in range(self.n_cgroups):
                    cg = &self.cgroups[k]
                    for i in range(cg.n * cg.n_g * cg.n_q):
                        if cg.gband[i] >= 0:
                            self.AB[cg.gband[i]] += cg.G[i]
                            self.AB[cg.gtband[i]] += cg.G[i]
                    for i in range(cg.n * cg.n_q * cg.n_q):
                        if cg.hband[i] >= 0:
                            self.AB[cg.hband[i]] += cg.H[i] / bp
                if self._factor() != 0:
                    return -2
                self.h_factored = h
            dgbtrs(&trans, &N, &self.kl, &self.ku, &nrhs, self.AB, &self.ldab, self.ipiv, self.rhs, &N, &info)
            size = 0.0
            for i in range(n):
                acc = self.rhs[self.perm[i]]
                if not isfinite(acc):
                    return -3
                j = self.free_dofs[i]
                q[j] += acc
                v[j] += gamma / (beta * h) * acc
                qdd[j] += bp * acc
                acc = fabs(acc) / self.dof_scale[i]
                size = acc if acc > size else size
            for i in range(m):
                lam[i] += bp * self.rhs[self.perm[n + i]]
            if size <= self.tol_inc:
                viol = 0.0
                if m:
                    self._constraints(q, NULL, 0)
                    for k in range(self.n_cgroups):
                        cg = &self.cgroups[k]
                        for i in range(cg.n * cg.n_g):
                            acc = fabs(cg.g[i]) / self.row_scale[cg.rows[i]]
                            viol = acc if acc > viol else viol
                if viol <= self.tol_con:
                    for i in range(n_all):
                        a[i] += (1 - af) / (1 - am) * qdd[i]
                    return it
            if self.modified and size > self.contraction * previous:
                self.factored = 0
            elif size > 1e3 * previous and it > 2:
                self.factored = 0
                return -1
            previous = size
        self.factored = 0
        return -1
