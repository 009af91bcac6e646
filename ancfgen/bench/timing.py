"""Kernel timing calls shared by the roofline, strategies and specializations reports and by
``benchmarks/kernels.py``: the timing beam, one force and one force + tangent call of a kernel on it, the
floating-point work of a call, the median of repeated calls."""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable
from functools import partial

import numpy as np

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.mesh import Material, Mesh, Section, straight_line
from ancfgen.model.surface import is_surface, rectangle, surface_mesh
from ancfgen.model.volume import box, is_solid, volume_mesh

MATERIAL = Material(2.1e11, 0.3, 7850.0)  # the timing beam: steel, 0.1 m square section, 2 m long
SECTION = Section("rectangle", 0.1, 0.1)


def bench_mesh(el: ElementType, n_el: int) -> Mesh:
    """The timing beam along x with n_el elements; for a plate or shell variant, a flat 2 m x 2 m plate of the
    beam's steel and thickness, n_el // n_y x n_y elements (n_y = isqrt(n_el): 16 x 16 for 256); for a solid,
    the beam as a 2 m x 0.1 m x 0.1 m box of n_el // 4 x 2 x 2 bricks."""
    if is_solid(el.info):
        return volume_mesh(el, box(2.0, SECTION.height, SECTION.width), max(1, n_el // 4), 2, 2, MATERIAL)
    if is_surface(el.info):
        n_y = max(1, math.isqrt(n_el))
        return surface_mesh(el, rectangle(2.0, 2.0), max(1, n_el // n_y), n_y, SECTION.height, MATERIAL)
    return straight_line(el, [0.0] * el.dim, [2.0] + [0.0] * (el.dim - 1), n_el, MATERIAL, SECTION)


def kernel_calls(el: ElementType, n_el: int) -> tuple[Callable[[], object], Callable[[], object]]:
    """(force, force + tangent): calls of ``el`` on the timing beam of ``n_el`` elements at one random deformed
    state."""
    mesh = bench_mesh(el, n_el)
    asm = Assembly(mesh, np.zeros(mesh.n_dof, bool))
    e = mesh.e_ref + 1e-3 * np.random.default_rng(0).standard_normal(mesh.n_dof)
    args = (asm.dofs, e, mesh.params, asm.pp, asm.rdofs, np.zeros(asm.n_free))
    return partial(el.evaluate, *args), partial(el.evaluate, *args, asm.kmap, np.zeros(asm.nnz))


def flops_per_element(el: ElementType, tangent: bool) -> int:
    """Floating-point operations of one element call of the quadrature kernels: per point, the generated
    code's operation counts (gradient, or Hessian and tangent contraction) plus the generic interpolation and
    force multiply-adds (generated/<variant>.json), times the points of each term."""
    total = 0
    for term, info in zip(el.terms, el.flavor.terms):
        per_point = info.flops_interp + info.flops_force
        per_point += info.ops_hess + info.flops_tangent if tangent else info.ops_grad
        total += per_point * len(term.weights)
    return total


def median_call(fn: Callable[[], object], repeats: int) -> float:
    """Median seconds of ``repeats`` calls of ``fn`` after one warm-up call."""
    fn()
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - t0)
    return statistics.median(samples)
