"""Ready-made multibody models built from the library: the flexible slider-crank.

Slider-crank: a rigid crank of length l1 turning about the origin by theta(t) (a prescribed drive), an ANCF
connecting rod of length l2 pinned to the crank tip, and a massless slider: the rod's far end moves on the
x axis. With a rigid rod the slider follows x_s = l1 cos theta + sqrt(l2^2 - l1^2 sin^2 theta).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ancfgen.model.assembly import Assembly
from ancfgen.model.constraints import Constraints, prescribe
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Mesh, Section, straight_line
from ancfgen.model.rigid import RigidBody2D


@dataclass
class Mechanism:
    """A built multibody model: its rod mesh, assembly, loads, constraints and initial coordinates ``q0``."""

    mesh: Mesh
    assembly: Assembly
    loads: LoadSet
    constraints: Constraints
    q0: np.ndarray


def rigid_slider_position(theta, l1: float, l2: float):
    """x_s(theta) of the rigid slider-crank."""
    return l1 * np.cos(theta) + np.sqrt(l2**2 - (l1 * np.sin(theta)) ** 2)


def slider_crank(n_el: int, angle: Callable[[float], float], l1: float = 0.15, l2: float = 0.30,
                 rod_material: Material | None = None, rod_section: Section | None = None,
                 crank_density: float = 7800.0, variant: str = "cable2d", gravity: float = 0.0) -> Mechanism:
    """Crank at theta(0) = angle(0) (must be in (0, pi) so the mechanism is not at a dead centre),
    rod straight from the crank tip to the slider on the x axis. Default rod: aluminium (E = 2e11 would be
    steel-stiff; pass a Material), circular section d = 1 cm."""
    rod_material = rod_material or Material(7e10, 0.3, 2770.0)
    rod_section = rod_section or Section("circle", diameter=0.01)
    theta0 = float(angle(0.0))
    tip = np.array([l1 * np.cos(theta0), l1 * np.sin(theta0)])
    slider = np.array([rigid_slider_position(theta0, l1, l2), 0.0])
    mesh = straight_line(ElementType(variant), tip, slider, n_el, rod_material, rod_section)
    crank = RigidBody2D.rectangle(l1, 0.02, 0.01, crank_density, tuple(tip / 2), theta0)
    asm = Assembly(mesh, np.zeros(mesh.n_dof + 3, bool), (crank,))
    loads = LoadSet(mesh, asm.n_dof)
    if gravity:
        loads.add_gravity([0.0, -gravity])
        loads.add_dof_force(asm.body_dofs(0)[1], -gravity * crank.mass)
    cs = Constraints(asm.n_dof)
    body = asm.body_dofs(0)
    cs.add("rigid_point_ground2d", body, [-l1 / 2, 0.0, 0.0, 0.0], label="crank pivot")
    cs.add("rigid_point_node2d", body + [mesh.dof(0, "r", i) for i in range(2)], [l1 / 2, 0.0],
           label="crank-rod pin")
    cs.add("coordinate", [body[2]], [angle], label="crank drive")
    prescribe(cs, mesh, n_el, "r", 1, 0.0)  # the slider's guide
    return Mechanism(mesh, asm, loads, cs, asm.e_ref)
