"""Stage 1 of the runtime -- model: element types and their kernel strategies, meshes, assembly, loads,
constraints, rigid bodies, prescribed motions.

What a structure is and how its forces, tangents and constraints are evaluated; no solver, no scene, no file.
Imports only ``ancfgen.kernels`` and ``ancfgen.generated``.
"""
