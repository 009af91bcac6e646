"""Build the generated kernels: one extension per variant, from generated/<variant>_binding.pyx + <variant>.c.

Compiler flags: ancfgen/kernels/buildflags.py (-O3, -march=native unless ANCFGEN_MARCH says otherwise). The
extensions are translated (Cython) and compiled (build_ext) one per core in parallel.
"""

import json
import os
import runpy
from pathlib import Path

from Cython.Build import cythonize
from setuptools import Extension, setup

HERE = Path(__file__).parent
# one definition, shared with the on-demand kernels of ancfgen.kernels.cache (run by path: ancfgen is not
# importable yet)
buildflags = runpy.run_path(str(HERE / "ancfgen" / "kernels" / "buildflags.py"))
flags = buildflags["compile_flags"]()
# generated/_built_for.txt: the processor the prebuilt extensions are for; built for another one (a tree
# moved, a shared filesystem), every extension is rebuilt, not kept as up to date (buildflags' docstring)
stamp_path = HERE / "generated" / buildflags["STAMP"]
stamp = buildflags["build_stamp"](flags)
stale = stamp_path.exists() and buildflags["prebuilt_problem"](stamp_path.parent) is not None
stamp_path.write_text(json.dumps(stamp) + "\n")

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

cores = os.cpu_count() or 1
setup(ext_modules=cythonize(extensions, language_level=3, quiet=True, nthreads=cores),
      options={"build_ext": {"parallel": cores, "force": stale}})
