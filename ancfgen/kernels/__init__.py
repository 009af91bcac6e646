"""Stage 0 of the runtime -- kernels: the compiled modules and what they need at run time.

The typed metadata of the variants in ``ancfgen.generated`` (``variants``: the one reader of the emitted JSON,
option checking), the one on-demand kernel cache (``cache``), specialized kernels (``specialize``), the C
compiler flags shared with setup.py (``buildflags``) and the batch ABI header every kernel includes
(``ancfgen_abi.h``). Imports nothing of the stages above; the cache derives on demand through
``ancfgen.symbolic`` (inside its build, never at import).
"""
