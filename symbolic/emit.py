"""Rendering: kernel IR -> files in generated/ (C kernels, header, Cython binding, JSON metadata).

Generic: it prints SymPy expressions as C and fills logic-free Jinja templates (StrictUndefined); it knows
nothing of ANCF. Output is deterministic and stamped with variant, template, spec hash, SymPy version and
operation counts.

    render_element(ir) -> {filename: text}
    generate(names, out_dir) / check(names, out_dir) -> write, or diff against what is committed
"""

from __future__ import annotations

import difflib
import json
import time
from importlib import resources
from pathlib import Path

import jinja2
import sympy as sp
from sympy.printing.c import C99CodePrinter

from .constraints import derive_constraint, library_hash
from .constraints import library as constraint_library
from .derive import derive_element
from .elements import VARIANTS, get_spec
from .ir import CseBlock, ElementIR, TermIR
from .loads import load_functions


class KernelPrinter(C99CodePrinter):
    """C99 with small integer and half powers written as products, divisions and sqrt; integers and
    rationals beyond 2^53 (folded parameters: exact products of binary fractions) as one correctly rounded
    double literal (a C integer constant would overflow)."""

    @staticmethod
    def _double(expr) -> str:
        return f"({float(expr)!r})" if expr < 0 else repr(float(expr))

    def _print_Integer(self, expr):
        return self._double(expr) if abs(expr.p) >= 2**53 else super()._print_Integer(expr)

    def _print_Rational(self, expr):
        return self._double(expr) if max(abs(expr.p), expr.q) >= 2**53 else super()._print_Rational(expr)

    def _print_Pow(self, expr):
        base, exp = expr.as_base_exp()
        b = self.parenthesize(base, 100)
        if exp.is_Integer and 1 <= exp <= 4:
            return f"({'*'.join([b] * int(exp))})"
        if exp.is_Integer and -4 <= exp <= -1:
            return f"(1.0/({'*'.join([b] * int(-exp))}))"
        if exp == sp.Rational(1, 2):
            return f"sqrt({self._print(base)})"
        if exp == -sp.Rational(1, 2):
            return f"(1.0/sqrt({self._print(base)}))"
        if exp.is_Rational and exp.q == 2 and abs(exp.p) <= 7:
            k = abs(int(exp.p)) // 2
            val = "*".join([b] * k + [f"sqrt({self._print(base)})"])
            return f"({val})" if exp > 0 else f"(1.0/({val}))"
        return super()._print_Pow(expr)


_printer = KernelPrinter()


def c_expr(expr: sp.Expr) -> str:
    return _printer.doprint(sp.sympify(expr))


def c_lines(block: CseBlock, targets: list[str], ret: str | None = None) -> list[str]:
    """Temporaries as const doubles, then ``target = output;`` (or ``return`` for the target 'return')."""
    lines = [f"const double {sym} = {c_expr(expr)};" for sym, expr in block.temporaries]
    for target, expr in zip(targets, block.outputs):
        lines.append(f"return {c_expr(expr)};" if target == "return" else f"{target} = {c_expr(expr)};")
    return lines


def _hess_targets(n: int) -> list[str]:
    out = []
    for i in range(n):
        for j in range(i, n):
            out.append(f"h[{i * n + j}]" if i == j else f"h[{i * n + j}] = h[{j * n + i}]")
    return out


def _c_array(name: str, values: list[float]) -> list[str]:
    """A static const double array, every value printed to round-trip (repr) and eight to a line."""
    rows = [", ".join(repr(float(v)) for v in values[k:k + 8]) for k in range(0, len(values), 8)]
    return [f"static const double {name}[{len(values)}] = {{", *(f"    {r}," for r in rows), "};"]


def _fixed_rule(prefix: str, t: TermIR, n_m: int, n_vectors: int, rule: dict | None) -> dict:
    """How the eval kernel reads the term's quadrature: the runtime arguments (np_, tab_, w_), or with
    ``rule`` ({"table": n_points x n_m x n_vectors, "weights": n_points}) compile-time constants."""
    if rule is None:
        return {"np": f"np_{t.name}", "tab": f"tab_{t.name}", "w": f"w_{t.name}", "rule_code": []}
    n_points = len(rule["weights"])
    table = [float(v) for point in rule["table"] for row in point for v in row]
    if len(table) != n_points * n_m * n_vectors:
        raise ValueError(f"term {t.name}: a fixed rule of {n_points} points needs a table of "
                         f"{n_points} x {n_m} x {n_vectors} values, got {len(table)}")
    return {"np": f"NPF_{prefix}", "tab": f"TABF_{prefix}", "w": f"WF_{prefix}",
            "rule_code": [f"/* fixed quadrature: {n_points} points compiled in (eval ignores np_, tab_, w_) */",
                          f"#define NPF_{prefix} {n_points}",
                          *_c_array(f"TABF_{prefix}", table), *_c_array(f"WF_{prefix}", rule["weights"])]}


def _term_context(t: TermIR, n_vectors: int, dim: int, prefix: str = "", rule: dict | None = None) -> dict:
    if "*/" in t.description:  # it is printed inside a C comment
        raise ValueError(f"term {t.name}: the description {t.description!r} contains '*/'")
    n_m = len(t.quantities) + len(t.fixed)
    g = [f"g[{k}]" for k in range(t.n_q)]
    hess = c_lines(t.hess, ["const double psi"] + g + _hess_targets(t.n_q))
    grad = c_lines(t.grad, ["const double psi"] + g)
    return {
        "name": t.name,
        "description": t.description,
        "quantities": [list(q) for q in t.quantities],
        "fixed": [[list(m), list(pt)] for m, pt in t.fixed],
        "n_m": n_m,
        "n_q": t.n_q,
        "n_p": t.n_p,
        "ref_code": c_lines(t.ref, [f"p[{k}]" for k in range(t.n_p)]) or ["(void)qb; (void)xi; (void)c; (void)p;"],
        "psi_code": c_lines(t.psi, ["return"]),
        "grad_code": grad + ["return psi;"],
        "hess_code": hess + ["return psi;"],
        "ops_psi": t.psi.op_count(),
        "ops_grad": t.grad.op_count(),
        "ops_hess": t.hess.op_count(),
        # multiply-adds of the generic parts per point (interpolation, force and tangent contraction)
        "flops_interp": 2 * n_m * dim * n_vectors,
        "flops_force": 2 * n_vectors * n_m * dim,
        "flops_tangent": 2 * n_vectors * dim * t.n_q * n_m + 2 * n_vectors * n_vectors * dim * dim * n_m,
        **_fixed_rule(prefix, t, n_m, n_vectors, rule),
    }


def _environment() -> jinja2.Environment:
    loader = jinja2.FunctionLoader(lambda name: resources.files("ancfgen.templates").joinpath(name).read_text())
    return jinja2.Environment(loader=loader, undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
                              autoescape=False)


def _header(ir: ElementIR, template: str, comment: str, ops: dict) -> str:
    lines = [
        f"{ir.name} -- {ir.title}",
        "generated by ancfgen -- do not edit; regenerate with `ancfgen generate`",
        f"template: {template}",
        f"spec hash: {ir.spec_hash}",
        f"sympy: {sp.__version__}",
        "operation count per point (psi / grad / grad+hess): "
        + "; ".join(f"{k}: {v}" for k, v in ops.items()),
    ]
    if comment == "//":
        return "\n".join(f"// {ln}" for ln in lines)
    if comment == "#":
        return "\n".join(f"# {ln}" for ln in lines)
    return "/*\n" + "\n".join(f" * {ln}" for ln in lines) + "\n */"


def render_element(ir: ElementIR, rules: dict[str, dict] | None = None) -> dict[str, str]:
    """The files of ``ir``; ``rules`` ({term name: {"table", "weights"}}) compiles those terms' quadrature in."""
    rules = rules or {}
    unknown = set(rules) - {t.name for f in ir.flavors for t in f.terms}
    if unknown:
        raise ValueError(f"{ir.name}: fixed rules for unknown terms {sorted(unknown)}")
    flavors = [{"id": f.id, "options": dict(f.options),
                "terms": [_term_context(t, ir.n_vectors, ir.n_components, f"{f.id}_{t.name}", rules.get(t.name))
                          for t in f.terms]} for f in ir.flavors]
    ops = {f"{f['id']}.{t['name']}": f"{t['ops_psi']}/{t['ops_grad']}/{t['ops_hess']}"
           for f in flavors for t in f["terms"]}
    n = ir.n_vectors
    n_mass = len(ir.mass_densities)
    context = {
        "name": ir.name,
        "n_vectors": n,
        "n_components": ir.n_components,  # D: components per nodal vector
        "n_directions": len(ir.directions),
        "n_dof": ir.n_dof,
        "n_params": len(ir.params),
        "scale_code": [f"s[{a}] = {c_expr(s)};" for a, s in enumerate(ir.vector_scale)],
        "mass_code": c_lines(ir.mass, [f"m[{k}]" for k in range(n_mass * n * n)]),
        "mass_size": n_mass * n * n,
        "mass_stride": "NV * NV" if n_mass == 1 else f"{n_mass} * NV * NV",
        "mass_doc": "out[el, a*NV + b] = scalar mass matrix M_s of element el." if n_mass == 1 else
                    f"out[el, k*NV*NV + a*NV + b] = scalar mass matrix M_s^k of element el, k = 0..{n_mass - 1}: "
                    f"density {', '.join(ir.mass_densities)}.",
        "gravity_code": c_lines(ir.gravity, [f"f[{k}]" for k in range(n)]),
        "flavors": flavors,
        "term_names": repr({f["id"]: tuple(t["name"] for t in f["terms"]) for f in flavors}),
    }
    env = _environment()
    files = {}
    for template, filename, comment in (("kernels.c.j2", f"{ir.name}.c", "/*"),
                                        ("kernels.h.j2", f"{ir.name}.h", "/*"),
                                        ("binding.pyx.j2", f"{ir.name}_binding.pyx", "#")):
        text = env.get_template(template).render(header=_header(ir, template, comment, ops), **context)
        files[filename] = text
    meta = {
        "generated": "by ancfgen -- do not edit",
        "name": ir.name,
        "title": ir.title,
        "spec_hash": ir.spec_hash,
        "sympy": sp.__version__,
        "dim": ir.dim,
        # only where they differ from the defaults (components x, y[, z]; one density), so that the metadata
        # of the other variants does not change
        **({"components": list(ir.components)} if ir.components != ("x", "y", "z")[: ir.dim] else {}),
        **({"component_mass": list(ir.component_mass), "mass_densities": list(ir.mass_densities)}
           if n_mass > 1 else {}),
        "n_nodes": ir.n_nodes,
        "n_vectors": n,
        "n_dof": ir.n_dof,
        "directions": list(ir.directions),
        "domain": [list(d) for d in ir.domain],
        "node_vectors": [[v, list(k)] for v, k in ir.node_vectors],
        "params": [p for p, _ in ir.params],
        "basis": [list(b) for b in ir.basis],
        "options": {k: list(v) for k, v in ir.options},
        "shape_coefficients": [[str(c) for c in row] for row in ir.shape_coefficients],
        "flavors": [
            {"id": f["id"], "options": f["options"],
             "terms": [{k: t[k] for k in ("name", "quantities", "fixed", "n_m", "n_q", "n_p", "ops_psi", "ops_grad",
                                          "ops_hess", "flops_interp", "flops_force", "flops_tangent")}
                       | {"default_quadrature": list(ft.default_quadrature)}
                       for t, ft in zip(f["terms"], fir.terms)]}
            for f, fir in zip(flavors, ir.flavors)
        ],
    }
    files[f"{ir.name}.json"] = json.dumps(meta, indent=1, sort_keys=False) + "\n"
    return files


def render_variant(name: str, option_sets: list[dict[str, str]] | None = None,
                   specialization: dict | None = None) -> tuple[dict[str, str], float]:
    """The files of variant ``name`` ({filename: text}) and the seconds it took: for its prebuilt option sets
    (what generated/ holds), or only for ``option_sets`` (the on-demand kernels of ``ancfgen.jit``; nothing is
    written here). ``specialization`` (see ancfgen.specialize): {"constants": {parameter: value}} folded into
    the expressions, {"rules": {term: {"table", "weights"}}} compiled in as constant arrays."""
    t0 = time.perf_counter()
    specialization = specialization or {}
    unknown = set(specialization) - {"constants", "rules"}
    if unknown:
        raise ValueError(f"{name}: unknown specialization keys {sorted(unknown)}; known: constants, rules")
    ir = derive_element(get_spec(name), option_sets, specialization.get("constants"))
    files = render_element(ir, specialization.get("rules"))
    return files, time.perf_counter() - t0


def render_loads() -> dict[str, str]:
    """generated/loads.py: the configuration-dependent loads as plain Python functions."""
    from sympy.printing.pycode import PythonCodePrinter

    printer = PythonCodePrinter({"standard": "python3"})
    functions = []
    for f in load_functions():
        lines = [f"{sym} = {printer.doprint(expr)}" for sym, expr in f.code.temporaries]
        lines += [f"{name} = {printer.doprint(expr)}" for name, expr in zip(f.outputs, f.code.outputs)]
        functions.append({"name": f.name, "doc": f.doc, "inputs": f.inputs, "lines": lines,
                          "returns": f.outputs})
    header = "\n".join(f"# {ln}" for ln in (
        "loads -- configuration-dependent loads",
        "generated by ancfgen -- do not edit; regenerate with `ancfgen generate`",
        "template: loads.py.j2", f"sympy: {sp.__version__}"))
    return {"loads.py": _environment().get_template("loads.py.j2").render(header=header, functions=functions)}


def render_constraints() -> dict[str, str]:
    """generated/constraints.{c,h} and constraints_binding.pyx: every constraint type of the library."""
    kinds = []
    for spec in constraint_library():
        k = derive_constraint(spec)
        n = k.n_q
        g = [f"g[{i}]" for i in range(k.n_g)]
        kinds.append({
            "name": k.name, "description": k.description, "n_q": n, "n_g": k.n_g, "n_c": len(k.params),
            "n_c_alloc": max(len(k.params), 1),
            "residual_code": c_lines(k.residual, g),
            "jacobian_code": c_lines(k.jacobian, g + [f"G[{i}]" for i in range(k.n_g * n)]),
            "hessian_code": c_lines(k.hessian, _hess_targets(n)),
            "ops": f"{k.residual.op_count()}/{k.jacobian.op_count()}/{k.hessian.op_count()}",
        })
    sizes = repr({k["name"]: (k["n_q"], k["n_g"], k["n_c"]) for k in kinds})
    env = _environment()
    files = {}
    for template, filename, comment in (("constraints.c.j2", "constraints.c", "/*"),
                                        ("constraints.h.j2", "constraints.h", "/*"),
                                        ("constraints_binding.pyx.j2", "constraints_binding.pyx", "#")):
        lines = ["constraints -- the constraint library (ancfgen.symbolic.constraints)",
                 "generated by ancfgen -- do not edit; regenerate with `ancfgen generate`",
                 f"template: {template}", f"library hash: {library_hash()}", f"sympy: {sp.__version__}"]
        header = ("/*\n" + "\n".join(f" * {ln}" for ln in lines) + "\n */" if comment == "/*"
                  else "\n".join(f"# {ln}" for ln in lines))
        files[filename] = env.get_template(template).render(header=header, constraints=kinds, sizes=sizes)
    return files


def generate(names: list[str] | None, out_dir: Path, check: bool = False, log=print) -> int:
    """Regenerate (or with check=True compare against) generated/ files; returns the number of stale files.
    Without names: every variant and the load functions."""
    stale = 0
    jobs = [(n, lambda n=n: render_variant(n)) for n in (names or list(VARIANTS))]
    if not names:
        jobs.append(("loads", lambda: (render_loads(), 0.0)))
        jobs.append(("constraints", lambda: (render_constraints(), 0.0)))
    for name, job in jobs:
        t0 = time.perf_counter()
        files, _ = job()
        log(f"{name}: derived and rendered in {time.perf_counter() - t0:.1f} s")
        for filename, text in files.items():
            path = out_dir / filename
            old = path.read_text() if path.exists() else None
            if old == text:
                continue
            stale += 1
            if check:
                diff = difflib.unified_diff((old or "").splitlines(True), text.splitlines(True),
                                            f"committed/{filename}", f"derived/{filename}", n=1)
                log("".join(list(diff)[:80]) or f"{filename}: missing")
            else:
                path.write_text(text)
                log(f"  wrote {path}")
    return stale
