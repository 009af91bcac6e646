"""Kernels on demand: a flavor (option set and law) that generated/ does not hold is derived, rendered and
compiled into a cache keyed by a content hash, then loaded from there.

    load(variant, options, law=None, specialization=None, closed_form=False)
        -> JitKernels(key, meta, module, path, built)

Key: sha256 of everything that decides the compiled module (``key_inputs``): the variant's spec hash, the
option set and law, the specialization (folded parameter values and compiled-in quadrature rules: the sha256
of their canonical JSON; see ancfgen.kernels.specialize), the templates, the batch ABI header, the sources of
the derivation (symbolic/*.py, symbolic/elements/*.py), the SymPy, Cython, NumPy, Python and compiler
versions, the compiler and its flags (``ancfgen.kernels.buildflags``, the ones of setup.py), the target those
flags resolve to on this CPU (``-march=native``: gcc's cc1 or clang's -cc1 options, ``_target``) and the format
of a cache entry.

Cache: ``$ANCFGEN_CACHE`` or ``$XDG_CACHE_HOME/ancfgen/kernels`` (default ``~/.cache/ancfgen/kernels``)::

    <key>/             a complete entry: <variant>.c/.h/.json, <module>.pyx/.c, <module><EXT_SUFFIX>,
                       build.log, manifest.json (the key's inputs and the sha256 and size of every file)
    <key>.lock/        the claim of a build (owner.json: pid, host, token; its mtime is the heartbeat)
    <key>.failed/      the last failed build: its sources and build.log
    <key>.tmp-<pid>-<host>-*/   a build in progress (its builder's pid and a hash of its host name)

Protocol: an entry is used only when its manifest matches its files (otherwise it is corrupted: rebuilt). A
build claims ``<key>.lock`` by ``os.mkdir`` (atomic), re-checks the entry, builds in a temp dir inside the cache
and renames it to ``<key>`` (atomic), then releases the claim. A second process waits for the claim to go and
loads the first one's result; a claim whose heartbeat is older than ``ANCFGEN_CACHE_STALE`` seconds (default
60; the builder refreshes it every 2 s) or whose owner on this host is dead is broken. The lock only saves
duplicate work: two builds of one key are still safe, since the final rename fails for the second one, which
then uses the first's entry. A module is loaded with importlib under a name unique to its key.

A builder stopped by an exception or an interrupt removes its temporary directory; one that died without a
word (SIGKILL, a crash) leaves it behind, and the next build in the cache removes the temporary directories
whose builder on this host is dead. A build is announced on the ``ancfgen.kernels.cache`` logger (INFO: the
variant, options, law, specialization, where it goes; when it ends) and, when that logger shows INFO and
stderr is a terminal, its phase and seconds are redrawn there with every heartbeat (``ancfgen run`` shows the
logger's INFO records).
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import logging
import os
import shutil
import socket
import subprocess
import sys
import sysconfig
import threading
import time
import traceback
import uuid
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from importlib import resources
from pathlib import Path
from types import ModuleType
from typing import Any

from ancfgen.kernels.buildflags import compile_flags, cpu_identity
from ancfgen.kernels.specialize import Payload
from ancfgen.kernels.variants import variant_info

log = logging.getLogger("ancfgen.kernels.cache")

FORMAT = 1  # of a cache entry and of this module's build recipe: bump when either changes
HEARTBEAT = 2.0  # seconds between refreshes of a claim's mtime by its builder


class JitBuildError(RuntimeError):
    """A kernel build failed; ``log_path`` is its compiler log."""

    def __init__(self, message: str, log_path: Path):
        """``message`` names the variant, options and log; ``log_path`` the compiler log."""
        super().__init__(message)
        self.log_path = log_path


@dataclass(frozen=True)
class JitKernels:
    """A loaded cache entry: the variant metadata (one flavor), the binding module and where it lives."""

    key: str
    meta: dict[str, Any]  # the entry's <variant>.json (VariantInfo.from_json reads it)
    module: ModuleType
    path: Path
    built: bool  # compiled by this call (False: loaded from the cache)


# ---- the key ------------------------------------------------------------------------------------------------

def cache_root() -> Path:
    """The cache directory: $ANCFGEN_CACHE, else $XDG_CACHE_HOME/ancfgen/kernels, else ~/.cache/ancfgen/kernels."""
    if os.environ.get("ANCFGEN_CACHE"):
        return Path(os.environ["ANCFGEN_CACHE"]).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "ancfgen" / "kernels"


def _compiler() -> list[str]:
    return (os.environ.get("CC") or sysconfig.get_config_var("CC") or "cc").split()


@cache
def _compiler_version(cc: tuple[str, ...]) -> str:
    try:
        out = subprocess.run([*cc, "--version"], check=False, capture_output=True, text=True, timeout=30)
        return out.stdout.strip() or out.stderr.strip()
    except (OSError, subprocess.SubprocessError) as err:
        return f"unavailable: {err}"


def target_options(verbose: str) -> tuple[str, ...]:
    """The target options of the compiler proper in the ``-v`` output of a compiler driver: gcc's cc1 line
    (``-march=`` resolved, every ``-m`` feature, ``-mtune=``, the ``--param`` cache sizes) or clang's ``-cc1``
    line (``-target-cpu``, ``-target-feature``, ``-tune-cpu`` and their values); () without such a line."""
    for line in verbose.splitlines():
        words = line.split()
        gcc = bool(words) and words[0].endswith("cc1")
        if gcc or "-cc1" in words:
            valued = ("--param",) if gcc else ("-target-cpu", "-target-feature", "-tune-cpu")
            return tuple(w for i, w in enumerate(words)
                         if (gcc and w.startswith("-m")) or w in valued or (i > 0 and words[i - 1] in valued))
    return ()


@cache
def _target(cc: tuple[str, ...], flags: tuple[str, ...]) -> list[str]:
    """What ``flags`` (``-march=native``) resolve to on this CPU: ``target_options`` of ``cc flags -E -v -``
    (once per process), so that a cache shared by different processors never loads code built for another
    one. Without them (a compiler whose ``-v`` this does not read, or one that fails) the CPU's flags."""
    try:
        out = subprocess.run([*cc, *flags, "-E", "-v", "-"], check=False, capture_output=True, text=True,
                             stdin=subprocess.DEVNULL, timeout=30)
        options = target_options(out.stderr)
    except (OSError, subprocess.SubprocessError):
        options = ()
    return list(options) or [f"cpu: {cpu_identity()}"]


def _sources(package: str, suffix: str) -> list[tuple[str, str]]:
    files = resources.files(package)
    return sorted((p.name, p.read_text()) for p in files.iterdir() if p.name.endswith(suffix))


def _abi_header() -> Path:
    """ancfgen_abi.h, the batch ABI every kernel includes (next to this module)."""
    return Path(str(resources.files("ancfgen.kernels").joinpath("ancfgen_abi.h")))


def specialization_hash(specialization: Payload) -> str:
    """sha256 of a specialization's canonical JSON (floats as repr: exact)."""
    return hashlib.sha256(json.dumps(specialization, sort_keys=True).encode()).hexdigest()


def key_inputs(variant: str, options: dict[str, str], specialization: Payload | None = None,
               closed_form: bool = False, law: str | None = None) -> dict[str, Any]:
    """Everything the compiled module depends on (the options completed with the variant's defaults); a
    specialization adds the key "specialization", the closed-form kernels the key "closed_form" (general
    kernels keep their keys). Reads the variant's
    metadata and the sources, not the derivation: finding a built entry needs no SymPy."""
    from importlib.metadata import version

    import Cython
    import numpy

    info = variant_info(variant)
    cc = tuple(_compiler())
    return ({"specialization": specialization_hash(specialization)} if specialization else {}) | (
        {"closed_form": True} if closed_form else {}) | {
        "format": FORMAT,
        "variant": variant,
        "spec_hash": info.spec_hash,
        "options": dict(sorted(info.complete_options(options).items())),
        "law": info.complete_law(law),
        "templates": {n: hashlib.sha256(t.encode()).hexdigest() for n, t in _sources("ancfgen.templates", ".j2")},
        "abi": hashlib.sha256(_abi_header().read_bytes()).hexdigest(),
        # the derivation: symbolic/*.py, the element modules (one may import another's terms) and the laws
        "derivation": {n: hashlib.sha256(t.encode()).hexdigest() for n, t in _sources("ancfgen.symbolic", ".py")}
        | {f"{pkg}/{n}": hashlib.sha256(t.encode()).hexdigest()
           for pkg in ("elements", "materials") for n, t in _sources(f"ancfgen.symbolic.{pkg}", ".py")},
        "sympy": version("sympy"),
        "cython": Cython.__version__,
        "numpy": numpy.__version__,
        "python": sys.version,
        "ext_suffix": sysconfig.get_config_var("EXT_SUFFIX"),
        "compiler": list(cc),
        "compiler_version": _compiler_version(cc),
        "flags": compile_flags(),
        "target": _target(cc, tuple(compile_flags())),
    }


def cache_key(inputs: dict[str, Any]) -> str:
    """sha256 of ``key_inputs`` (canonical JSON)."""
    return hashlib.sha256(json.dumps(inputs, sort_keys=True).encode()).hexdigest()


def module_name(variant: str, key: str) -> str:
    """The import name of a cache entry's binding, unique to its key: ``ancfgen_jit_<variant>_<key[:16]>``."""
    return f"ancfgen_jit_{variant}_{key[:16]}"


# ---- entries ------------------------------------------------------------------------------------------------

def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def entry_problem(entry: Path, key: str) -> str | None:
    """Why ``entry`` cannot be used (missing, no or bad manifest, a file missing or not matching its checksum),
    or None when it is complete."""
    if not entry.is_dir():
        return "missing"
    try:
        manifest = json.loads((entry / "manifest.json").read_text())
    except (OSError, ValueError) as err:
        return f"manifest unreadable: {err}"
    if manifest.get("key") != key or manifest.get("format") != FORMAT:
        return "manifest of another key or format"
    for name, (size, digest) in manifest.get("files", {}).items():
        path = entry / name
        if not path.is_file():
            return f"{name} missing"
        if path.stat().st_size != size or _sha256(path) != digest:
            return f"{name} does not match its checksum"
    if manifest.get("module_file") not in manifest.get("files", {}):
        return "manifest without the module"
    return None


_loaded: dict[str, tuple[dict[str, Any], ModuleType]] = {}  # key -> (meta, module) imported in this process


def _import(entry: Path, key: str) -> tuple[dict[str, Any], ModuleType]:
    if key in _loaded:  # a module cannot be imported twice under one name; a rebuilt entry has the same code
        return _loaded[key]
    manifest = json.loads((entry / "manifest.json").read_text())
    name = manifest["module"]
    spec = importlib.util.spec_from_file_location(name, entry / manifest["module_file"])
    if spec is None or spec.loader is None:
        raise ImportError(f"cache entry {entry}: {manifest['module_file']} is not a loadable module")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    meta = json.loads((entry / f"{manifest['inputs']['variant']}.json").read_text())
    _loaded[key] = (meta, module)
    return meta, module


# ---- the claim ----------------------------------------------------------------------------------------------

def _stale_after() -> float:
    return float(os.environ.get("ANCFGEN_CACHE_STALE", "60"))


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _lock_stale(lock: Path, stale_after: float) -> str | None:
    """The token of a stale claim (heartbeat too old, or its owner on this host is dead), else None."""
    try:
        owner = json.loads((lock / "owner.json").read_text())
        age = time.time() - (lock / "owner.json").stat().st_mtime
    except (OSError, ValueError):  # being created or removed: judge by the directory's age
        try:
            age = time.time() - lock.stat().st_mtime
        except OSError:
            return None
        return "" if age > stale_after else None
    if age > stale_after or (owner.get("host") == socket.gethostname() and not _pid_alive(owner.get("pid", 0))):
        return owner.get("token", "")
    return None


def _break(lock: Path, token: str) -> None:
    """Move a stale claim aside (atomic: one breaker wins); put it back if it turned out to be a new claim."""
    aside = lock.with_name(f"{lock.name}.stale-{uuid.uuid4().hex[:8]}")
    try:
        os.rename(lock, aside)
    except OSError:
        return
    try:
        now = json.loads((aside / "owner.json").read_text()).get("token", "")
    except (OSError, ValueError):
        now = ""
    if token and now != token:  # a live claim taken since we looked: give it back if we can
        try:
            os.rename(aside, lock)
            return
        except OSError:
            pass
    log.warning("broke the stale build claim %s", lock)
    shutil.rmtree(aside, ignore_errors=True)


class _Claim:
    """Ownership of ``<key>.lock`` with a heartbeat thread refreshing its mtime (and calling ``tick``, the
    progress of the build, with every beat)."""

    def __init__(self, lock: Path):
        self.lock, self.token, self._stop = lock, uuid.uuid4().hex, threading.Event()
        self.tick: Callable[[], None] = lambda: None
        owner = {"pid": os.getpid(), "host": socket.gethostname(), "token": self.token, "since": time.time()}
        (lock / "owner.json").write_text(json.dumps(owner))
        self._thread = threading.Thread(target=self._beat, daemon=True)
        self._thread.start()

    def _beat(self) -> None:
        while not self._stop.wait(HEARTBEAT):
            try:
                os.utime(self.lock / "owner.json")
            except OSError:
                return
            self.tick()

    def release(self) -> None:
        """Stop the heartbeat and remove the claim."""
        self._stop.set()
        self._thread.join()
        shutil.rmtree(self.lock, ignore_errors=True)


def _claim_or_wait(root: Path, key: str, entry: Path, timeout: float | None) -> _Claim | None:
    """Our claim of the build, or None once another process completed the entry while we waited."""
    lock = root / f"{key}.lock"
    t0, said = time.monotonic(), False
    while True:
        try:
            os.mkdir(lock)
            return _Claim(lock)
        except FileExistsError:
            pass
        if entry_problem(entry, key) is None:
            return None
        stale = _lock_stale(lock, _stale_after())
        if stale is not None:
            _break(lock, stale)
            continue
        if not said:
            log.info("waiting for another process building %s", entry)
            said = True
        if timeout is not None and time.monotonic() - t0 > timeout:
            raise TimeoutError(f"gave up waiting {timeout} s for the build claim {lock}")
        time.sleep(0.1)


# ---- the build ----------------------------------------------------------------------------------------------

_HOST = hashlib.sha256(socket.gethostname().encode()).hexdigest()[:8]  # in the name of a build's temporary dir


def _temporary(root: Path, key: str) -> Path:
    """A new temporary directory of a build: ``<key>.tmp-<pid>-<host>-<random>``."""
    tmp = root / f"{key}.tmp-{os.getpid()}-{_HOST}-{uuid.uuid4().hex[:8]}"
    tmp.mkdir()
    return tmp


def remove_dead_builds(root: Path) -> list[Path]:
    """Remove the temporary directories of builds whose builder on this host is dead (killed without a word:
    SIGKILL, a crash); returns them. Those of live builders and of other hosts stay."""
    removed = []
    for tmp in root.glob("*.tmp-*"):
        pid, _, rest = tmp.name.rpartition(".tmp-")[2].partition("-")
        host = rest.partition("-")[0]
        if tmp.is_dir() and pid.isdigit() and host == _HOST and not _pid_alive(int(pid)):
            shutil.rmtree(tmp, ignore_errors=True)
            removed.append(tmp)
    if removed:
        log.info("removed %d temporary build director%s of dead builders in %s", len(removed),
                 "y" if len(removed) == 1 else "ies", root)
    return removed


class _Announcer:
    """A build's announcement on the logger, and its progress on a terminal: ``phase(text)`` names what it
    does; ``tick()`` (the claim's heartbeat) redraws the phase and the seconds on stderr when the logger shows
    INFO and stderr is a terminal; ``done()`` clears that line."""

    def __init__(self, what: str, entry: Path):
        self.what, self.text, self.t0 = what, "starting", time.monotonic()
        self.live = log.isEnabledFor(logging.INFO) and sys.stderr.isatty()
        log.info("compiling kernels for %s (cached at %s): once, some 10-30 s", what, entry)

    def phase(self, text: str) -> None:
        """What the build does now (shown at once on a terminal)."""
        self.text = text
        self.tick()

    def tick(self) -> None:
        """Redraw the progress line (a terminal only)."""
        if self.live:
            sys.stderr.write(f"\r  {self.text}, {time.monotonic() - self.t0:4.0f} s ")
            sys.stderr.flush()

    def done(self) -> None:
        """Clear the progress line."""
        if self.live:
            sys.stderr.write("\r" + " " * 72 + "\r")
            sys.stderr.flush()


def describe(variant: str, options: dict[str, str], law: str | None, specialization: Payload | None,
             closed_form: bool) -> str:
    """A build in words: the variant, its options and law, and a specialization or the closed form."""
    what = " (specialized)" if specialization else " (closed form)" if closed_form else ""
    return f"{variant} {options}" + (f" law {law}" if law else "") + what

# run in a child process (its own interpreter: the compiler's output goes to the log, a crash stays there)
_COMPILE = """
import json, sys
from Cython.Build import cythonize
from setuptools import Distribution, Extension

job = json.loads(sys.argv[1])
ext = Extension(job["module"], sources=job["sources"], include_dirs=[".", job["abi"]], extra_compile_args=job["flags"])
dist = Distribution({"ext_modules": cythonize([ext], language_level=3, quiet=True), "script_args": []})
cmd = dist.get_command_obj("build_ext")
cmd.inplace, cmd.build_temp = True, "build"
cmd.ensure_finalized()
cmd.run()
"""


def _build(variant: str, options: dict[str, str], law: str | None, inputs: dict[str, Any], key: str, root: Path,
           entry: Path, specialization: Payload | None, closed_form: bool,
           phase: Callable[[str], None] = lambda text: None) -> None:
    """Render, compile and install ``entry`` (with ``specialization.json`` when specialized), telling ``phase``
    what it does; on failure keep ``<key>.failed/build.log`` and raise; stopped by an interrupt (or
    SystemExit), remove its temporary directory and let it go on."""
    tmp = _temporary(root, key)
    try:
        _build_in(variant, options, law, inputs, key, root, entry, specialization, closed_form, phase, tmp)
    except (KeyboardInterrupt, SystemExit):  # not a failed build: nothing to keep
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _build_in(variant: str, options: dict[str, str], law: str | None, inputs: dict[str, Any], key: str,
              root: Path, entry: Path, specialization: Payload | None, closed_form: bool,
              phase: Callable[[str], None], tmp: Path) -> None:
    """_build in the temporary directory ``tmp``."""
    from ancfgen.symbolic.emit import render_variant

    name = module_name(variant, key)
    logfile = tmp / "build.log"
    t0 = time.perf_counter()
    try:
        try:
            phase("deriving and rendering the kernels (SymPy)")
            files, t_render = render_variant(variant, [(options, law)], specialization, closed_form)
            if specialization:
                files["specialization.json"] = json.dumps(specialization, sort_keys=True) + "\n"
            for filename, text in files.items():
                target = f"{name}.pyx" if filename == f"{variant}_binding.pyx" else filename
                (tmp / target).write_text(text)
            job = {"module": name, "sources": [f"{name}.pyx", f"{variant}.c"], "flags": inputs["flags"],
                   "abi": str(_abi_header().parent)}
            with open(logfile, "w") as out:
                what = " (specialized)" if specialization else " (closed form)" if closed_form else ""
                out.write(f"ancfgen.kernels.cache build of {variant} {options}{what}"
                          f"\nkey {key}\n"
                          f"rendered in {t_render:.2f} s\n{json.dumps(job)}\n\n")
                out.flush()
                env = dict(os.environ, CC=" ".join(inputs["compiler"]))
                phase("compiling them (Cython, C compiler)")
                proc = subprocess.run([sys.executable, "-c", _COMPILE, json.dumps(job)], check=False, cwd=tmp, stdout=out, stderr=subprocess.STDOUT, env=env)
            if proc.returncode != 0:
                raise RuntimeError(f"the compiler exited with status {proc.returncode}")
            module_file = f"{name}{inputs['ext_suffix']}"
            if not (tmp / module_file).is_file():
                raise RuntimeError(f"the build produced no {module_file}")
        except Exception:
            with open(logfile, "a") as out:
                out.write("\n" + traceback.format_exc())
            raise
    except Exception as err:
        failed = root / f"{key}.failed"
        shutil.rmtree(failed, ignore_errors=True)
        shutil.rmtree(tmp / "build", ignore_errors=True)
        os.rename(tmp, failed)
        raise JitBuildError(f"building kernels for {variant} with options {options} failed ({err}); "
                            f"compiler log: {failed / 'build.log'}", failed / "build.log") from err
    shutil.rmtree(tmp / "build", ignore_errors=True)
    seconds = time.perf_counter() - t0
    with open(logfile, "a") as out:
        out.write(f"\nbuilt in {seconds:.2f} s\n")
    listed = sorted(p.name for p in tmp.iterdir() if p.is_file())
    manifest = {"format": FORMAT, "key": key, "module": name, "module_file": module_file, "inputs": inputs,
                "seconds": {"generate": t_render, "compile": seconds - t_render},
                "files": {n: [(tmp / n).stat().st_size, _sha256(tmp / n)] for n in listed}}
    (tmp / "manifest.json").write_text(json.dumps(manifest, indent=1) + "\n")
    if entry.exists():  # corrupted (we hold the claim and checked): move it aside, then take its place
        aside = root / f"{key}.corrupt-{uuid.uuid4().hex[:8]}"
        os.rename(entry, aside)
        shutil.rmtree(aside, ignore_errors=True)
    try:
        os.rename(tmp, entry)
    except OSError:  # another build (without our claim) got there first: use its entry when it is complete
        shutil.rmtree(tmp, ignore_errors=True)
        if entry_problem(entry, key) is not None:
            raise
    shutil.rmtree(root / f"{key}.failed", ignore_errors=True)


def load(variant: str, options: dict[str, str] | None = None, *, law: str | None = None,
         specialization: Payload | None = None, closed_form: bool = False,
         wait_timeout: float | None = None) -> JitKernels:
    """The kernels of ``variant`` for exactly ``options`` (completed with the defaults) and ``specialization``
    (ancfgen.kernels.specialize.Specialization.payload), from the cache, built first when missing or corrupted.
    Raises JitBuildError (naming variant, options and the compiler log) when the build fails."""
    inputs = key_inputs(variant, options or {}, specialization, closed_form, law)
    options, law = inputs["options"], inputs["law"]
    key = cache_key(inputs)
    root = cache_root()
    entry = root / key
    problem = entry_problem(entry, key)
    if problem is None:
        meta, module = _import(entry, key)
        return JitKernels(key, meta, module, entry, built=False)
    root.mkdir(parents=True, exist_ok=True)
    claim = _claim_or_wait(root, key, entry, wait_timeout)
    built = False
    if claim is not None:
        try:
            problem = entry_problem(entry, key)
            if problem is not None:
                if problem != "missing":
                    log.warning("cache entry %s is corrupted (%s): rebuilding", entry, problem)
                remove_dead_builds(root)
                what = describe(variant, options, law, specialization, closed_form)
                announce = _Announcer(what, entry)
                claim.tick = announce.tick
                t0 = time.perf_counter()
                try:
                    _build(variant, options, law, inputs, key, root, entry, specialization, closed_form,
                           announce.phase)
                finally:
                    announce.done()
                log.info("compiled kernels for %s in %.1f s", what, time.perf_counter() - t0)
                built = True
        finally:
            claim.release()
    problem = entry_problem(entry, key)
    if problem is not None:
        raise RuntimeError(f"cache entry {entry} for {variant} {options} is unusable after its build: {problem}")
    meta, module = _import(entry, key)
    return JitKernels(key, meta, module, entry, built)


def clear(root: Path | None = None) -> None:
    """Remove the whole cache (the same as deleting its directory)."""
    shutil.rmtree(root or cache_root(), ignore_errors=True)
