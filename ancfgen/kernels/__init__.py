"""Stage 0 -- kernels: the compiled modules and what they need at run time.

Loading the prebuilt kernels of ``ancfgen.generated`` (variant metadata), the one on-demand kernel cache
(``cache``), specialized kernels (``specialize``), the kernel strategies and their measured defaults
(``strategies``) and the C compiler flags shared with setup.py (``buildflags``). Imports nothing of the
stages above; SymPy only inside the functions that build a kernel on demand (through ``ancfgen.symbolic``).
"""
