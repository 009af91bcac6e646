"""Kernels on demand (ancfgen.kernels.cache): the cache key, concurrent builds, corrupted entries, failed builds, the
ElementType fallback, and JIT-built kernels equal to the prebuilt ones.

One cable2d build (two processes racing for it) is shared by the module; compiles take 5-20 s each."""

from __future__ import annotations

import json
import logging
import os
import re
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest

from ancfgen.kernels import cache as jit
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.mesh import Material, Section, straight_line

CABLE = {"axial_strain": "green", "curvature": "cubed"}  # prebuilt: built through the JIT for the comparison
BEAM_NEW = {"hypothesis": "plane_strain", "poisson": "full"}  # with the diagonal law: not prebuilt
MATERIAL = Material(E=2.1e5, nu=0.3, rho=7.8e-3)
SECTION = Section("rectangle", height=0.1, width=0.05)

LOAD = """
import json, sys, time
from ancfgen.kernels import cache as jit
t0 = time.perf_counter()
k = jit.load(sys.argv[1], json.loads(sys.argv[2]))
print(json.dumps({"built": k.built, "path": str(k.path), "seconds": time.perf_counter() - t0}))
"""


def _load_in_process(variant: str, options: dict, cache: Path) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", LOAD, variant, json.dumps(options)],
                            env=dict(os.environ, ANCFGEN_CACHE=str(cache)), stdout=subprocess.PIPE, text=True)


@pytest.fixture(scope="module")
def cache(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("kernel-cache")


@pytest.fixture(autouse=True)
def _use_cache(cache, monkeypatch):
    monkeypatch.setenv("ANCFGEN_CACHE", str(cache))
    monkeypatch.delenv("ANCFGEN_MARCH", raising=False)


@pytest.fixture(scope="module")
def raced(cache) -> list[dict]:
    """Two processes ask for the same missing entry at once: one builds, the other waits and loads it."""
    procs = [_load_in_process("cable2d", CABLE, cache) for _ in range(2)]
    outs = [json.loads(p.communicate(timeout=300)[0]) for p in procs]
    assert all(p.returncode == 0 for p in procs)
    print(f"\ncable2d flavor built in {max(o['seconds'] for o in outs if o['built']):.1f} s (with process start)")
    return outs


def _mesh(el: ElementType, n_el: int = 3):
    return straight_line(el, [0.1, 0.2], [1.9, 0.8], n_el, MATERIAL, SECTION)


def _forces(el: ElementType, seed: int = 1):
    m = _mesh(el)
    asm = Assembly(m, np.zeros(m.n_dof, bool))
    e = m.e_ref + 0.05 * np.random.default_rng(seed).standard_normal(m.n_dof)
    Q, K, W = asm.internal(e, energy=True)
    return Q, K.toarray(), W


# ---- the key ------------------------------------------------------------------------------------------------

def test_key_changes_with_every_input(monkeypatch):
    import dataclasses
    import importlib.metadata

    import Cython

    base = jit.cache_key(jit.key_inputs("cable2d", CABLE))
    assert jit.cache_key(jit.key_inputs("cable2d", CABLE)) == base  # deterministic
    assert jit.cache_key(jit.key_inputs("cable2d", {"axial_strain": "green"})) != base  # options
    assert jit.cache_key(jit.key_inputs("beam2d_full", {})) != base  # variant
    changed = {}

    def mutate(name, apply):
        with monkeypatch.context() as mp:
            apply(mp)
            changed[name] = jit.cache_key(jit.key_inputs("cable2d", CABLE))

    info = jit.variant_info("cable2d")
    mutate("spec", lambda mp: mp.setattr(jit, "variant_info", lambda v: dataclasses.replace(info, spec_hash="0" * 16)))
    real_sources = jit._sources

    def edited(package, suffix, which):
        out = real_sources(package, suffix)
        return [(n, t + "\n") for n, t in out] if package == which else out

    mutate("templates", lambda mp: mp.setattr(jit, "_sources", lambda p, s: edited(p, s, "ancfgen.templates")))
    mutate("derivation", lambda mp: mp.setattr(jit, "_sources", lambda p, s: edited(p, s, "ancfgen.symbolic")))
    real_version = importlib.metadata.version
    mutate("sympy", lambda mp: mp.setattr(importlib.metadata, "version",
                                          lambda d: "0.0" if d == "sympy" else real_version(d)))
    mutate("cython", lambda mp: mp.setattr(Cython, "__version__", "0.0"))
    mutate("compiler", lambda mp: mp.setenv("CC", "clang"))
    mutate("compiler version", lambda mp: mp.setattr(jit, "_compiler_version", lambda cc: "cc 0.0"))
    mutate("flags", lambda mp: mp.setenv("ANCFGEN_MARCH", "x86-64-v2"))
    mutate("target", lambda mp: mp.setattr(jit, "_target", lambda cc, flags: ["-march=znver4"]))
    mutate("format", lambda mp: mp.setattr(jit, "FORMAT", jit.FORMAT + 1))
    assert len(set(changed.values()) | {base}) == len(changed) + 1, changed


# `gcc -march=native -E -v -` on two processors (the cc1 lines shortened) and `clang -march=native -E -v -`
GCC_ROCKETLAKE = """Target: x86_64-linux-gnu
COLLECT_GCC_OPTIONS='-O3' '-march=native' '-E' '-v'
 /usr/lib/gcc/x86_64-linux-gnu/12/cc1 -E -quiet -v -imultiarch x86_64-linux-gnu - -march=rocketlake -mmmx \
-mavx512f -mno-sse4a --param l1-cache-size=48 --param l2-cache-size=491520 -mtune=rocketlake -O3 -dumpbase -
#include "..." search starts here:"""
GCC_ZNVER3 = GCC_ROCKETLAKE.replace("rocketlake", "znver3").replace("-mavx512f -mno-sse4a", "-mno-avx512f -msse4a")
CLANG = """clang version 16.0.6
 "/usr/lib/llvm-16/bin/clang" -cc1 -triple x86_64-pc-linux-gnu -E -main-file-name - -mrelocation-model pic \
-fdebug-compilation-dir=/home/u -target-cpu znver3 -target-feature +avx2 -target-feature -avx512f -tune-cpu generic \
-O3 -o - -x c -"""


def test_target_options_read_the_compiler_proper():
    gcc = jit.target_options(GCC_ROCKETLAKE)
    assert gcc == ("-march=rocketlake", "-mmmx", "-mavx512f", "-mno-sse4a", "--param", "l1-cache-size=48",
                   "--param", "l2-cache-size=491520", "-mtune=rocketlake")
    assert jit.target_options(CLANG) == (
        "-target-cpu", "znver3", "-target-feature", "+avx2", "-target-feature", "-avx512f",
        "-tune-cpu", "generic")  # not the working directory
    assert jit.target_options("gcc: error: unrecognized command-line option") == ()


def test_key_carries_the_cpu(monkeypatch):
    """A cache shared by two processors: -march=native resolves to another target on each, and so do the keys;
    one processor always finds its own."""
    def on(cpu):
        with monkeypatch.context() as mp:
            mp.setattr(jit, "_target", lambda cc, flags: list(jit.target_options(cpu)))
            return jit.cache_key(jit.key_inputs("cable2d", CABLE))

    assert on(GCC_ROCKETLAKE) != on(GCC_ZNVER3)
    assert on(GCC_ROCKETLAKE) == on(GCC_ROCKETLAKE) and on(GCC_ZNVER3) == on(GCC_ZNVER3)


def test_target_of_this_compiler(monkeypatch):
    """-march=native is resolved, not kept as the word "native"; a portable build's target is another."""
    monkeypatch.delenv("ANCFGEN_MARCH", raising=False)
    native = jit.key_inputs("cable2d", CABLE)["target"]
    assert native and "-march=native" not in native
    monkeypatch.setenv("ANCFGEN_MARCH", "x86-64")
    assert jit.key_inputs("cable2d", CABLE)["target"] != native
    assert jit._target(("no-such-compiler",), ())[0].startswith("cpu: ")  # then the CPU's flags


def test_flags_are_setup_pys():
    """One definition of the compile flags: setup.py runs ancfgen/kernels/buildflags.py."""
    from ancfgen.kernels.buildflags import compile_flags

    assert compile_flags({}) == ["-O3", "-std=c99", "-fno-math-errno", "-march=native"]  # the default
    assert compile_flags({"ANCFGEN_MARCH": "x86-64-v3"})[-1] == "-march=x86-64-v3"
    assert compile_flags({"ANCFGEN_MARCH": "none"}) == compile_flags({"ANCFGEN_MARCH": ""}) == [
        "-O3", "-std=c99", "-fno-math-errno"]
    assert '"kernels" / "buildflags.py"' in (Path(__file__).parents[1] / "setup.py").read_text()


def test_cache_root(monkeypatch, tmp_path):
    monkeypatch.setenv("ANCFGEN_CACHE", str(tmp_path / "c"))
    assert jit.cache_root() == tmp_path / "c"
    monkeypatch.delenv("ANCFGEN_CACHE")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert jit.cache_root() == tmp_path / "ancfgen" / "kernels"


# ---- builds -------------------------------------------------------------------------------------------------

def test_concurrent_builds_build_once(raced):
    assert sorted(o["built"] for o in raced) == [False, True]  # one built, the other waited and loaded
    assert raced[0]["path"] == raced[1]["path"]
    entry = Path(raced[0]["path"])
    assert jit.entry_problem(entry, entry.name) is None
    assert not list(entry.parent.glob("*.lock")) and not list(entry.parent.glob("*.tmp-*"))
    manifest = json.loads((entry / "manifest.json").read_text())
    assert manifest["inputs"]["options"] == dict(sorted(CABLE.items()))
    assert manifest["module_file"] in manifest["files"]


def test_jit_kernels_equal_the_prebuilt_ones(raced):
    """The same option set, prebuilt and built on demand: the same forces, tangent and energy, and the entry
    is loaded from the cache (no compile) in this process."""
    t0 = time.perf_counter()
    jitted = ElementType("cable2d", CABLE, jit=True)
    print(f"\nload from the cache: {time.perf_counter() - t0:.3f} s")
    prebuilt = ElementType("cable2d", CABLE)
    assert jitted.cache_path == Path(raced[0]["path"]) and prebuilt.cache_path is None
    assert jitted.module is not prebuilt.module and jitted.flavor.id == prebuilt.flavor.id
    for a, b in zip(_forces(jitted), _forces(prebuilt)):
        np.testing.assert_array_equal(a, b)
    c = np.ascontiguousarray(_mesh(jitted).params)
    np.testing.assert_array_equal(jitted.mass(c), prebuilt.mass(c))
    np.testing.assert_array_equal(jitted.gravity(c), prebuilt.gravity(c))


def test_corrupted_entry_is_rebuilt(raced, caplog):
    entry = Path(raced[0]["path"])
    manifest = json.loads((entry / "manifest.json").read_text())
    so = entry / manifest["module_file"]
    with open(so, "r+b") as f:
        f.truncate(so.stat().st_size // 2)
    assert "checksum" in jit.entry_problem(entry, entry.name)
    with caplog.at_level(logging.INFO, logger="ancfgen.kernels.cache"):
        k = jit.load("cable2d", CABLE)
    assert any("is corrupted" in r.message for r in caplog.records)
    assert any(r.message.startswith("compiling kernels for cable2d") and f"(cached at {entry})" in r.message
               for r in caplog.records)
    assert k.built and k.path == entry and jit.entry_problem(entry, entry.name) is None
    # a fresh process loads the rebuilt entry without compiling
    proc = _load_in_process("cable2d", CABLE, entry.parent)
    assert json.loads(proc.communicate(timeout=120)[0])["built"] is False
    good = (entry / "manifest.json").read_text()
    (entry / "manifest.json").write_text("{}")  # a manifest of nothing is corrupted too
    assert jit.entry_problem(entry, entry.name) is not None
    (entry / "manifest.json").write_text(good)


def test_failed_build_keeps_its_log(monkeypatch, cache):
    monkeypatch.setenv("ANCFGEN_MARCH", "no-such-cpu")  # the compiler rejects the flag
    key = jit.cache_key(jit.key_inputs("cable2d", CABLE))
    with pytest.raises(jit.JitBuildError) as info:
        jit.load("cable2d", CABLE)
    message = str(info.value)
    assert "cable2d" in message and "'curvature': 'cubed'" in message and str(info.value.log_path) in message
    assert info.value.log_path == cache / f"{key}.failed" / "build.log"
    text = info.value.log_path.read_text()
    assert "no-such-cpu" in text and "exited with status" in text
    assert not (cache / key).exists() and not (cache / f"{key}.lock").exists()


def test_stale_claims(tmp_path):
    lock = tmp_path / "k.lock"
    lock.mkdir()
    owner = lock / "owner.json"
    owner.write_text(json.dumps({"pid": os.getpid(), "host": jit.socket.gethostname(), "token": "t"}))
    assert jit._lock_stale(lock, 60) is None  # alive and beating
    os.utime(owner, (time.time() - 120, time.time() - 120))
    assert jit._lock_stale(lock, 60) == "t"  # no heartbeat for 2 min
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    owner.write_text(json.dumps({"pid": dead.pid, "host": jit.socket.gethostname(), "token": "u"}))
    assert jit._lock_stale(lock, 60) == "u"  # its owner is gone
    jit._break(lock, "u")
    assert not lock.exists()


# ---- the fallback -------------------------------------------------------------------------------------------

def test_options_not_prebuilt_fall_back_to_the_jit(raced, monkeypatch):
    """ElementType takes an option set missing from generated/ from the JIT (here: the raced entry, with the
    prebuilt flavor hidden from the metadata); jit=False refuses it as before."""
    import dataclasses

    from ancfgen.kernels.variants import variant_info
    from ancfgen.model import element

    info = variant_info("cable2d")
    hidden = dataclasses.replace(info, flavors=tuple(f for f in info.flavors if f.options != CABLE))
    monkeypatch.setattr(element, "variant_info", lambda variant: hidden)
    with pytest.raises(ValueError, match="not prebuilt"):
        ElementType("cable2d", CABLE, jit=False)
    el = ElementType("cable2d", CABLE)
    assert el.cache_path == Path(raced[0]["path"]) and el.flavor.options == CABLE
    assert _mesh(el, 2).element is el  # the mesh takes the element as built: no second build


def test_beam2d_full_plane_strain_diagonal_is_compiled_on_demand(caplog, cache):
    """A real option set that generated/ does not hold (beam2d_full plane strain with the diagonal material)."""
    with pytest.raises(ValueError, match="not prebuilt"):
        ElementType("beam2d_full", BEAM_NEW, jit=False, law="diagonal")
    with caplog.at_level(logging.INFO, logger="ancfgen.kernels.cache"):
        el = ElementType("beam2d_full", BEAM_NEW, law="diagonal")
    assert any("compiling kernels for beam2d_full" in r.message and "cached at" in r.message for r in caplog.records)
    assert el.cache_path.parent == cache and el.flavor.options == BEAM_NEW and el.flavor.law == "diagonal"
    # the diagonal material has no lambda: plane strain equals the prebuilt plane stress
    prebuilt = ElementType("beam2d_full", BEAM_NEW | {"hypothesis": "plane_stress"}, law="diagonal")
    for a, b in zip(_forces(el), _forces(prebuilt)):
        np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-13 * np.abs(b).max())


def test_a_scene_with_options_not_prebuilt_validates():
    from ancfgen.scene import Scene

    data = tomllib.loads((Path(__file__).parents[1] / "scenes" / "spin_up_beam2d_full.toml").read_text())
    data["element"]["options"] = BEAM_NEW
    data["material"]["law"] = "diagonal"
    scene = Scene.from_dict(data)
    assert scene.element.options == BEAM_NEW and scene.material.law == "diagonal"


# ---- announcements and dead builders (issue 15, item 5) ------------------------------------------------------

def _wait_for(pattern: str, root: Path, proc: subprocess.Popen, seconds: float = 300) -> Path:
    """The first path of ``root`` matching ``pattern``, once it exists (the process still running)."""
    deadline = time.monotonic() + seconds
    while not (found := list(root.glob(pattern))):
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.05)
    return found[0]


def test_a_compile_on_demand_is_announced_by_ancfgen_run(tmp_path, monkeypatch, capsys):
    """A scene whose kernels are built on demand (the cantilever's, specialized): `ancfgen run` says so on
    stderr, with the variant, options and where, before the pause, and when it is done."""
    from ancfgen.cli import main

    monkeypatch.setenv("ANCFGEN_CACHE", str(tmp_path / "cache"))
    text = (Path(__file__).parents[1] / "scenes" / "cantilever.toml").read_text()
    scene = tmp_path / "special.toml"
    scene.write_text(text.replace('variant = "cable2d"\n', 'variant = "cable2d"\nspecialize = ["quadrature"]\n'))
    assert main(["run", str(scene), "--out", str(tmp_path / "out")]) == 0
    err = capsys.readouterr().err
    assert re.search(r"^ancfgen: compiling kernels for cable2d \{'axial_strain': 'biot', 'curvature': 'material'\} "
                     r"\(specialized\) \(cached at " + re.escape(str(tmp_path / "cache")) + r"/\w+\)", err,
                     re.MULTILINE), err
    assert re.search(r"^ancfgen: compiled kernels for cable2d .* in \d+\.\d s$", err, re.MULTILINE), err


def test_a_build_shows_its_phase_and_seconds_on_a_terminal(monkeypatch, caplog):
    """On a terminal (and with the logger at INFO) the phase is redrawn in place with the seconds; elsewhere
    the announcement alone."""
    import io

    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    for stream, shown in ((Terminal(), True), (io.StringIO(), False)):
        monkeypatch.setattr(sys, "stderr", stream)
        with caplog.at_level(logging.INFO, logger="ancfgen.kernels.cache"):
            announce = jit._Announcer("cable2d {}", Path("/cache/k"))
            announce.phase("compiling them (Cython, C compiler)")
            announce.tick()
            announce.done()
        assert "compiling kernels for cable2d {} (cached at /cache/k)" in caplog.records[-1].message
        written = stream.getvalue()
        assert (re.fullmatch(r"(\r  compiling them \(Cython, C compiler\), +\d+ s ){2}\r +\r", written)
                is not None) == shown, written
        assert shown or written == ""


def test_an_interrupted_build_removes_its_temporary_directory(tmp_path):
    proc = _load_in_process("cable2d", CABLE, tmp_path)
    _wait_for("*.tmp-*", tmp_path, proc)
    proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=120)
    assert proc.returncode != 0
    assert not [p.name for p in tmp_path.iterdir()]  # no temporary directory, no claim, no failed build


def test_a_killed_builders_temporary_directory_is_removed_by_the_next_build(tmp_path, monkeypatch):
    """SIGKILL leaves the builder's directory and claim; the next build breaks the claim (its owner is dead),
    removes the directory and builds the entry."""
    proc = _load_in_process("cable2d", CABLE, tmp_path)
    tmp = _wait_for("*.tmp-*", tmp_path, proc)
    proc.kill()
    proc.communicate(timeout=60)
    assert tmp.is_dir() and list(tmp_path.glob("*.lock"))
    monkeypatch.setenv("ANCFGEN_CACHE", str(tmp_path))
    k = jit.load("cable2d", CABLE)
    assert k.built and jit.entry_problem(k.path, k.key) is None
    assert sorted(p.name for p in tmp_path.iterdir()) == [k.key]
