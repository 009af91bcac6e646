/*
 * ancfgen_abi.h -- the calling convention every compiled kernel and solver of ancfgen shares.
 *
 * Hand-written, the one definition: the generated kernels (templates/kernels.h.j2, constraints.h.j2), their
 * Cython bindings and the compiled time step (ancfgen/solvers/_stepper.pyx) include it.
 *
 * ancfgen_batch: everything one element-kernel call needs except the coordinates and the outputs, so that a
 * compiled solver can call any variant (and any strategy of it) through ancfgen_batch_eval. Term k of the
 * element has np[k] quadrature points, the shape-function table tab[k] (np[k] x rows x vectors), the weights
 * w[k] and the point parameters pp[k] (n_el x np[k] x n_p); dofs (n_el x NDOF) index the coordinates e, rdofs
 * (n_el x NDOF) the force vector Q (entries < 0 are skipped), kmap (n_el x NDOF^2) the tangent's CSR values Kv.
 * Q, Kv and energy may be NULL: a kernel adds the internal forces into Q and the tangent into Kv and writes the
 * strain energy per element.
 *
 * ancfgen_batch_dg: the energy-momentum discrete gradient of the strain energy between the coordinates e0 and e1
 * (symbolic/discrete_gradient.py), added into Q[rdofs]: (e1 - e0) . Q = W(e1) - W(e0), and its derivative by e1
 * into Kv[kmap] (not symmetric; Kv may be NULL); the batch's terms are the quadrature kernels'.
 *
 * ancfgen_constraint: n instances of one constraint type; dofs (n x n_q), parameters c (n x n_c), multipliers
 * lam (n x n_g, or NULL) -> residuals g (n x n_g), Jacobians G (n x n_g x n_q, or NULL), and with lam the
 * Hessian term H = d(G^T lam)/de (n x n_q x n_q, or NULL).
 */
#ifndef ANCFGEN_ABI_H
#define ANCFGEN_ABI_H

typedef struct {
    int n_el;
    const int* dofs;
    const double* c;
    const int* np;
    const double* const* tab;
    const double* const* w;
    const double* const* pp;
    const int* rdofs;
    const int* kmap;
} ancfgen_batch;

typedef void (*ancfgen_batch_eval)(const ancfgen_batch* b, const double* e, double* Q, double* Kv, double* energy);

typedef void (*ancfgen_batch_dg)(const ancfgen_batch* b, const double* e0, const double* e1, double* Q, double* Kv);

typedef void (*ancfgen_constraint)(int n, const int* dofs, const double* e, const double* c, const double* lam,
                                   double* g, double* G, double* H);

#endif
