"""Build the generated kernels: one extension per variant, from generated/<variant>_binding.pyx + <variant>.c.

Compiler flags: -O3 always; ANCFGEN_MARCH (e.g. "native") adds -march=... for a machine-specific build.
"""

import runpy
from pathlib import Path

from Cython.Build import cythonize
from setuptools import Extension, setup

HERE = Path(__file__).parent
# one definition, shared with the on-demand kernels of ancfgen.kernels.cache (run by path: ancfgen is not
# importable yet)
flags = runpy.run_path(str(HERE / "ancfgen" / "kernels" / "buildflags.py"))["compile_flags"]()

extensions = [
    Extension(
        f"ancfgen.generated.{pyx.stem}",
        sources=[f"generated/{pyx.name}", f"generated/{pyx.stem.removesuffix('_binding')}.c"],
        include_dirs=["generated", "ancfgen/kernels"],  # ancfgen_abi.h: the batch ABI
        extra_compile_args=flags,
    )
    for pyx in sorted((HERE / "generated").glob("*_binding.pyx"))
]

# the compiled time step of ancfgen.solvers.dynamics (hand-written runtime code, not generated)
extensions.append(Extension("ancfgen.solvers._stepper", sources=["ancfgen/solvers/_stepper.pyx"],
                            include_dirs=["ancfgen/kernels"], extra_compile_args=flags))

setup(ext_modules=cythonize(extensions, language_level=3, quiet=True))
