"""Stage 1 -- model: element types, meshes, assembly, loads, constraints, rigid bodies, prescribed motions.

What a structure is and how its forces, tangents and constraints are evaluated; no solver, no scene, no file.
Imports only ``ancfgen.kernels`` and ``ancfgen.generated``.
"""
