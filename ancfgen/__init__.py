"""ancfgen: ANCF finite elements derived symbolically, emitted as compiled kernels, solved statically.

Stages: ancfgen.symbolic (SymPy derivations) -> templates -> ancfgen.generated (compiled kernels) ->
runtime (scene -> mesh -> assembly -> solvers -> results).
"""

__version__ = "0.1.0"
