"""The house rules of the tree, read from the sources (ast): every import goes down the stages, none forms a
cycle, and SymPy stays in ``symbolic/``.

Stages, bottom to top (a module may import its own stage and the ones below):

    symbolic, templates   derivations (SymPy) and the templates they render
    generated             the emitted kernels (committed)
    kernels               loading compiled modules, the one kernel cache, specializations, strategies
    model                 element types, meshes, assembly, loads, constraints, rigid bodies
    solvers               static, dynamics (with its compiled step), eigen, band LU
    scene                 schema, reader, and the scene's model built once
    post                  time series, result files, plots, stresses
    study                 one scene end to end, sweeps, the model set-ups shared with tests and studies
    bench                 the reports of ``ancfgen bench``: they time the whole pipeline, the derivation
                          included (roofline's generation times), so like the command line they may reach
                          into symbolic/; nothing below imports them
    cli                   the command line
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
STAGES = ("symbolic", "templates", "generated", "kernels", "model", "solvers", "scene", "post", "study", "bench",
          "cli")
LEVEL = {"symbolic": 0, "templates": 0, "generated": 1, "kernels": 2, "model": 3, "solvers": 4, "scene": 5,
         "post": 6, "study": 7, "bench": 8, "cli": 9}
# the installed package: ancfgen/ plus the top-level folders installed as its subpackages (pyproject.toml)
FOLDERS = {"ancfgen": ROOT / "ancfgen", "ancfgen.symbolic": ROOT / "symbolic", "ancfgen.generated": ROOT / "generated",
           "ancfgen.templates": ROOT / "templates"}


def _modules() -> dict[str, Path]:
    out = {}
    for package, folder in FOLDERS.items():
        for path in folder.rglob("*.py"):
            rel = path.relative_to(folder).with_suffix("")
            parts = [p for p in rel.parts if p != "__init__"]
            if package == "ancfgen" and parts and parts[0] in ("symbolic", "generated", "templates"):
                continue
            out[".".join([package, *parts])] = path
    return out


MODULES = _modules()


def _stage(module: str) -> str | None:
    parts = module.split(".")
    if parts[0] != "ancfgen" or len(parts) == 1:
        return None
    return parts[1] if parts[1] in LEVEL else None


def _imports(module: str, path: Path, typing: bool = True) -> list[tuple[str, int]]:
    """(imported module, line) of every import in the file, function-level ones included, and those under
    ``if TYPE_CHECKING:`` when ``typing``; relative imports resolved against ``module``."""
    tree = ast.parse(path.read_text(), str(path))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    skip = set()
    if not typing:
        for node in ast.walk(tree):
            if isinstance(node, ast.If) and getattr(node.test, "id", getattr(node.test, "attr", None)) == "TYPE_CHECKING":
                skip |= {id(n) for n in ast.walk(node)}
    out = []
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            out += [(a.name, node.lineno) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            for a in node.names:  # "from pkg import module" imports the module
                sub = f"{base}.{a.name}"
                out.append((sub if sub in MODULES else base, node.lineno))
    return out


def test_every_module_has_a_stage():
    stray = [m for m in MODULES if m != "ancfgen" and _stage(m) is None]
    assert not stray, f"modules outside the stages {STAGES}: {stray}"


def test_imports_go_down_the_stages():
    upward = []
    for module, path in MODULES.items():
        mine = _stage(module)
        for target, line in _imports(module, path):
            theirs = _stage(target)
            if mine and theirs and LEVEL[theirs] > LEVEL[mine]:
                upward.append(f"{path.relative_to(ROOT)}:{line}: {mine} imports {target} ({theirs})")
    assert not upward, "upward imports:\n" + "\n".join(upward)


def test_no_import_cycles():
    """No cycle among the imports that run (type annotations under TYPE_CHECKING may name a module above, e.g.
    a strategy's ElementType; they still count for the direction of the stages)."""
    graph = {m: {t for t, _ in _imports(m, p, typing=False) if t in MODULES and t != m} for m, p in MODULES.items()}
    # a package's __init__ importing its own modules is not a cycle with them
    for m, targets in graph.items():
        graph[m] = {t for t in targets if not (MODULES[t].name == "__init__.py" and m.startswith(t + "."))}
    state: dict[str, int] = {}
    cycles = []

    def visit(m: str, stack: list[str]) -> None:
        state[m] = 1
        for t in sorted(graph[m]):
            if state.get(t) == 1:
                cycles.append(" -> ".join(stack[stack.index(t):] + [t]) if t in stack else f"{m} -> {t}")
            elif t not in state:
                visit(t, stack + [t])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])
    assert not cycles, "import cycles:\n" + "\n".join(cycles)


def test_sympy_only_in_symbolic():
    users = [f"{p.relative_to(ROOT)}:{line}" for m, p in MODULES.items() if _stage(m) != "symbolic"
             for t, line in _imports(m, p) if t.split(".")[0] == "sympy"]
    assert not users, f"SymPy imported outside symbolic/: {users}"


def test_the_runtime_stages_do_not_derive():
    """Above the kernels, nothing reaches into symbolic/ (what comes from a derivation is emitted)."""
    users = [f"{p.relative_to(ROOT)}:{line}: {t}" for m, p in MODULES.items()
             if _stage(m) in ("model", "solvers", "scene", "post", "study")
             for t, line in _imports(m, p) if _stage(t) == "symbolic"]
    assert not users, "runtime modules importing ancfgen.symbolic:\n" + "\n".join(users)


@pytest.mark.parametrize("scene", ["cantilever.toml", "pendulum.toml", "arc_beam2d_full.toml"])
def test_a_prebuilt_scene_imports_no_sympy(scene, tmp_path):
    """Running a scene whose kernels are prebuilt loads no SymPy module (a fresh interpreter): a cable, a dynamic
    pendulum, a curved beam2d_full with its pre-integrated default and the stress summary of a static run."""
    code = ("import sys, ancfgen.cli as c\n"
            f"status = c.main(['run', {str(ROOT / 'scenes' / scene)!r}, '--out', {str(tmp_path)!r}])\n"
            "loaded = sorted(m for m in sys.modules if m == 'sympy' or m.startswith('sympy.'))\n"
            "print('SYMPY', len(loaded), loaded[:5])\n"
            "sys.exit(status)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600, check=False)
    assert out.returncode == 0, out.stderr[-2000:]
    line = next(ln for ln in out.stdout.splitlines() if ln.startswith("SYMPY"))
    assert line.startswith("SYMPY 0 "), line
