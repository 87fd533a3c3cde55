"""Building: C code generation, gcc, a cache, and a low-overhead call wrapper.

``build(lowered)`` writes ``network_step`` and ``network_init`` as C, compiles them with gcc
(:data:`DEFAULT_FLAGS`) into a shared library and loads it with ``casadi.external``. Libraries
are cached under ``$NETSPEC_CACHE`` (default ``~/.cache/netspec``) by a hash of the functions'
serialized expression graphs, the CasADi version, the compiler and its flags (and, for a build
for the machine's own instruction set, the processor), so an unchanged circuit is built once.
Without a C compiler the functions run in CasADi's virtual machine, with one warning.

:class:`StepFunction` calls ``network_step`` through ``Function.buffer()`` with preallocated
numpy arrays: a normal CasADi call from Python costs 100-200 us in conversions, the buffer call
a few us. The arrays are owned by the wrapper and must stay alive as long as it does.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import os
import platform
import re
import shlex
import shutil
import subprocess
import tempfile
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from compiler.layout import NetworkLayout
from compiler.lower import LoweredNetwork

#: ``-O2`` for the machine's own instruction set (``-march=native``: on this project's AMD EPYC the
#: compiled plant's control step runs 1.13-1.16x faster than at plain ``-O2``, its VEX
#: three-operand forms saving register moves), with ``a * b + c`` kept as two roundings
#: (``-ffp-contract=off``: no fused multiply-add, which would change results in the last bit) and
#: ``sqrt`` one instruction (``-fno-math-errno``: the code never reads ``errno``). No flag here
#: reorders or approximates a floating-point operation, so every output is the bit of ``-O2``'s
#: (``tests/test_compiled_backend.py``, ``python scripts/flags_ab.py``). A compiler that refuses them gets
#: :data:`PORTABLE_FLAGS`, with a warning.
DEFAULT_FLAGS = ("-O2", "-march=native", "-ffp-contract=off", "-fno-math-errno")
#: what a build falls back to when the compiler refuses a flag of :data:`DEFAULT_FLAGS`
PORTABLE_FLAGS = ("-O2",)


def configured_flags() -> tuple[str, ...]:
    """The flags a build uses when none are given: ``$NETSPEC_CFLAGS`` (split as a shell would)
    when it is set, else :data:`DEFAULT_FLAGS`."""
    env = os.environ.get("NETSPEC_CFLAGS")
    return tuple(shlex.split(env)) if env is not None else DEFAULT_FLAGS


def cache_dir() -> Path:
    """Where built libraries are kept (``$NETSPEC_CACHE`` or ``~/.cache/netspec``)."""
    env = os.environ.get("NETSPEC_CACHE")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "netspec"


def _compiler_id(compiler: str) -> str:
    """The compiler's version and target (a gcc upgrade or another machine is another key)."""
    try:
        res = subprocess.run([compiler, "-dumpfullversion", "-dumpmachine"], capture_output=True, text=True, timeout=30)
        return res.stdout.strip().replace("\n", " ")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


@functools.cache
def processor_id() -> str:
    """The processor's model and instruction-set extensions (Linux: ``/proc/cpuinfo``'s first
    ``model name`` and ``flags``), else what ``platform`` says: a library built for the
    machine's own instruction set is another library on another processor (a cache shared
    between machines never hands one an instruction it lacks)."""
    try:
        info = Path("/proc/cpuinfo").read_text()
    except OSError:
        return platform.processor() or platform.machine()
    first = {}
    for line in info.splitlines():
        key, _, value = line.partition(":")
        first.setdefault(key.strip(), value.strip())
    return " ".join(first.get(k, "") for k in ("vendor_id", "model name", "flags", "Features", "CPU part"))


def native(flags: tuple[str, ...]) -> bool:
    """Whether ``flags`` build for the machine's own processor."""
    return any(f.startswith(("-march=native", "-mcpu=native", "-mtune=native")) for f in flags)


#: whether a build rewrites CasADi's helpers as :func:`inline_helpers` does (part of the cache key)
INLINE_HELPERS = True

#: CasADi's C99 ``fmin``/``fmax`` helpers and the comparisons that replace them
_MINMAX = {
    "casadi_real casadi_fmax(casadi_real x, casadi_real y) {\n/* Pre-c99 compatibility */\n#if __STDC_VERSION__ < 199901L\n"
    "  return x>y ? x : y;\n#else\n  return fmax(x, y);\n#endif\n}":
    "static inline casadi_real casadi_fmax(casadi_real x, casadi_real y) { return x>y ? x : y; }",
    "casadi_real casadi_fmin(casadi_real x, casadi_real y) {\n/* Pre-c99 compatibility */\n#if __STDC_VERSION__ < 199901L\n"
    "  return x<y ? x : y;\n#else\n  return fmin(x, y);\n#endif\n}":
    "static inline casadi_real casadi_fmin(casadi_real x, casadi_real y) { return x<y ? x : y; }",
}


def inline_helpers(code: str) -> str:
    """CasADi's generated C with its small helpers made inlinable.

    CasADi defines its helpers (``casadi_sq``, ``casadi_fmin``, ``casadi_copy``, ...) as external
    functions, and in a shared library built with ``-fPIC`` gcc calls every external function
    through the procedure linkage table, since another library could replace it: the plant's
    control step made about 2,300 such calls per 1 ms (``x*x`` among them), and every ``fmin`` and
    ``fmax`` then called libm's. Here every helper is ``static`` (so inlined where gcc likes), and
    ``fmin``/``fmax`` are the comparisons ``x<y ? x : y`` / ``x>y ? x : y``, which return the same
    double as libm's for every pair of numbers, signed zeros and infinities included (they differ
    only for a NaN, which no running model has; ``tests/test_build.py``). No operation changes, so
    the results are the same to the bit.
    """
    for old, new in _MINMAX.items():
        defined = old.split("{")[0].strip() + " {"  # the helper's signature: CasADi defines it only when used
        if defined not in code:
            continue
        if code.count(old) != 1:
            raise RuntimeError("CasADi's generated fmin/fmax helpers are not the ones compiler.build rewrites "
                               f"(CasADi {ca.__version__}); set compiler.build.INLINE_HELPERS = False")
        code = code.replace(old, new)
    return re.sub(r"^(casadi_real|casadi_int|void|int) (casadi_\w+\()", r"static \1 \2", code, flags=re.M)


def build_key(functions: list[ca.Function], compiler: str, flags: tuple[str, ...]) -> str:
    """Hash of everything that determines the library."""
    h = hashlib.sha256()
    parts = (*(f.serialize() for f in functions), ca.__version__, compiler, _compiler_id(compiler),
             platform.machine(), platform.system(), " ".join(flags), processor_id() if native(flags) else "",
             "inline-helpers-1" if INLINE_HELPERS else "")
    for part in parts:
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()[:24]


@dataclass(frozen=True)
class BuildInfo:
    """How a set of functions was built."""

    backend: str  # "c" or "casadi-vm"
    key: str
    library: Path | None
    cached: bool
    seconds: float
    flags: tuple[str, ...] = field(default=())


_warned_no_compiler = False
_warned_portable = False


def merged(f: ca.Function) -> ca.Function:
    """``f`` (an SX function) with its common subexpressions merged (``casadi.cse``): the same
    operations on the same values, so the same results to the bit, in fewer instructions. The
    plant's expressions are built piece by piece (the sensors' muscle lengths and the muscle
    step's, the contact forces in the sensors and in the forces), so the fused closed-loop step
    shrinks by almost half (51.8k to 28.2k instructions)."""
    sx_in = [ca.SX.sym(f.name_in(i), f.sparsity_in(i)) for i in range(f.n_in())]
    return ca.Function(f.name(), sx_in, ca.cse(f(*sx_in)), f.name_in(), f.name_out())


def compile_functions(
    functions: list[ca.Function],
    compiler: str = "gcc",
    flags: tuple[str, ...] | None = None,
    cache: Path | None = None,
) -> tuple[dict[str, ca.Function], BuildInfo]:
    """Generate C for ``functions``, compile them into one cached library, load them by name.

    Without the compiler the functions are returned as they are (CasADi's virtual machine),
    with one warning per process. ``flags`` default to :func:`configured_flags`; a compiler that
    refuses :data:`DEFAULT_FLAGS` builds with :data:`PORTABLE_FLAGS` (the same results), with one
    warning per process.
    """
    global _warned_no_compiler, _warned_portable
    flags = configured_flags() if flags is None else tuple(flags)
    t0 = time.perf_counter()
    key = build_key(functions, compiler, flags)
    if shutil.which(compiler) is None:
        if not _warned_no_compiler:
            warnings.warn(f"no C compiler '{compiler}' found: running the network in CasADi's virtual machine "
                          "(correct, but slower)", RuntimeWarning, stacklevel=2)
            _warned_no_compiler = True
        return ({f.name(): f for f in functions},
                BuildInfo("casadi-vm", key, None, False, time.perf_counter() - t0, flags))
    folder = (cache or cache_dir()) / key
    lib = folder / "libnetwork.so"
    cached = lib.exists()
    refused = None
    if not cached:
        folder.mkdir(parents=True, exist_ok=True)
        with _build_lock(folder):
            cached = lib.exists()  # another process built it while this one waited
            if not cached:
                refused = _build(functions, compiler, flags, folder, lib)
    if refused is not None:
        with contextlib.suppress(OSError):
            (folder / _LOCK).unlink()
            folder.rmdir()  # nothing was built under this key
        if not _warned_portable:
            warnings.warn(f"'{compiler}' refused {' '.join(flags)} ({refused}): building with "
                          f"{' '.join(PORTABLE_FLAGS)} (the same results, about 1.15x slower)", RuntimeWarning,
                          stacklevel=2)
            _warned_portable = True
        return compile_functions(functions, compiler, PORTABLE_FLAGS, cache)
    loaded = {f.name(): ca.external(f.name(), str(lib)) for f in functions}
    return loaded, BuildInfo("c", key, lib, cached, time.perf_counter() - t0, flags)


def generated_source(functions: list[ca.Function]) -> str:
    """CasADi's C for ``functions`` (one file, each exported under its name), its helpers
    rewritten by :func:`inline_helpers` (:data:`INLINE_HELPERS`)."""
    with tempfile.TemporaryDirectory() as tmp:
        gen = ca.CodeGenerator("network.c", {"with_header": False})
        for f in functions:
            gen.add(f)
        gen.generate(tmp + os.sep)
        code = (Path(tmp) / "network.c").read_text()
    return inline_helpers(code) if INLINE_HELPERS else code


def compile_source(name: str, source: str | Callable[[], str], compiler: str = "gcc",
                   flags: tuple[str, ...] | None = None, cache: Path | None = None, key: str | None = None) -> Path:
    """Compile C ``source`` (written here, not by CasADi alone: :mod:`compiler.lanes`) into a
    cached shared library ``lib<name>.so`` and return its path; keyed, locked and renamed into
    place as :func:`compile_functions` does. The key is the source's hash, or ``key`` (then
    ``source`` may be a function that writes it, called only when the library is built). A
    compiler that refuses :data:`DEFAULT_FLAGS` builds with :data:`PORTABLE_FLAGS`, with one
    warning per process.

    Raises
    ------
    RuntimeError
        No compiler, or the source does not compile.
    """
    global _warned_portable
    if shutil.which(compiler) is None:
        raise RuntimeError(f"no C compiler '{compiler}' found: {name} is C written by netspec and needs one")
    flags = configured_flags() if flags is None else tuple(flags)
    if key is None and not isinstance(source, str):
        raise ValueError("compile_source: a source written on demand needs a key")
    h = hashlib.sha256()
    for part in (source if key is None else key, compiler, _compiler_id(compiler), platform.machine(), platform.system(), " ".join(flags),
                 processor_id() if native(flags) else ""):
        h.update(part.encode())
        h.update(b"\0")
    folder = (cache or cache_dir()) / h.hexdigest()[:24]
    lib = folder / f"lib{name}.so"
    if lib.exists():
        return lib
    folder.mkdir(parents=True, exist_ok=True)
    with _build_lock(folder):
        if lib.exists():
            return lib
        with tempfile.TemporaryDirectory(dir=folder) as tmp:
            src, out = Path(tmp) / f"{name}.c", Path(tmp) / f"lib{name}.so"
            if not isinstance(source, str):
                source = source()
            src.write_text(source)
            cmd = [compiler, *flags, "-shared", "-fPIC", "-o", str(out), str(src), "-lm"]
            res = subprocess.run(cmd, capture_output=True, text=True)
            if res.returncode == 0:
                os.replace(src, folder / src.name)
                os.replace(out, lib)
                return lib
    if flags == DEFAULT_FLAGS:
        with contextlib.suppress(OSError):
            (folder / _LOCK).unlink()
            folder.rmdir()
        if not _warned_portable:
            warnings.warn(f"'{compiler}' refused {' '.join(flags)} ({res.stderr.strip()[-300:]}): building with "
                          f"{' '.join(PORTABLE_FLAGS)} (the same results, about 1.15x slower)", RuntimeWarning,
                          stacklevel=2)
            _warned_portable = True
        return compile_source(name, source, compiler, PORTABLE_FLAGS, cache, key)
    raise RuntimeError(f"building {name} failed: {' '.join(cmd)}\n{res.stderr[-2000:]}")


#: the file a build holds locked in its key's folder while it compiles
_LOCK = ".lock"


@contextlib.contextmanager
def _build_lock(folder: Path) -> Iterator[None]:
    """Hold ``folder``'s build lock: two processes that need the same library at once (the test
    files on two cores, a pool's workers) compile it once, the second waiting and then loading the
    first's. Without ``fcntl`` (not POSIX) there is no lock, and a concurrent build is only
    duplicated work: the library appears by an atomic rename either way."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not on this project's machines
        yield
        return
    with open(folder / _LOCK, "a") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def _build(functions: list[ca.Function], compiler: str, flags: tuple[str, ...], folder: Path, lib: Path) -> str | None:
    """Generate and compile ``functions`` into ``lib``; the compiler's message when it refused
    :data:`DEFAULT_FLAGS` (nothing built), else ``None``."""
    refused = None
    folder.mkdir(parents=True, exist_ok=True)  # again: a refused build that held the lock before removes it
    with tempfile.TemporaryDirectory(dir=folder) as tmp:
        (Path(tmp) / "network.c").write_text(generated_source(functions))
        out = Path(tmp) / "libnetwork.so"
        cmd = [compiler, *flags, "-shared", "-fPIC", "-o", str(out), str(Path(tmp) / "network.c"), "-lm"]
        res = subprocess.run(cmd, capture_output=True, text=True)
        if res.returncode != 0 and flags == DEFAULT_FLAGS:
            refused = res.stderr.strip()[-300:]
        elif res.returncode != 0:
            raise RuntimeError(f"building the network failed: {' '.join(cmd)}\n{res.stderr[-2000:]}")
        else:
            os.replace(Path(tmp) / "network.c", folder / "network.c")
            os.replace(out, lib)  # atomic: a concurrent build never sees half a file
    return refused


@dataclass(frozen=True)
class CompiledNetwork:
    """Callable ``network_step`` and ``network_init`` with the layout of their vectors."""

    lowered: LoweredNetwork
    step: ca.Function
    init: ca.Function
    info: BuildInfo

    @property
    def layout(self) -> NetworkLayout:
        return self.lowered.layout

    def stepper(self) -> StepFunction:
        return StepFunction(self)


def build(
    lowered: LoweredNetwork,
    compiler: str = "gcc",
    flags: tuple[str, ...] | None = None,
    cache: Path | None = None,
) -> CompiledNetwork:
    """Compile ``network_step`` and ``network_init`` (or reuse the cached library) and load them."""
    funcs, info = compile_functions([lowered.step, lowered.init], compiler, flags, cache)
    return CompiledNetwork(lowered, funcs["network_step"], funcs["network_init"], info)


def bind(fn: ca.Function, inputs: Sequence[np.ndarray], outputs: Sequence[np.ndarray]) -> tuple[object, Callable[[], None]]:
    """``fn`` through ``Function.buffer()`` bound once to preallocated arrays (30-60x cheaper than
    a normal call): ``trigger()`` reads ``inputs`` and writes ``outputs`` in place.

    The buffer holds raw pointers into the arrays: the caller keeps both the returned buffer and
    the arrays alive (a temporary crashes Python), and never rebinds them.
    """
    buf, trigger = fn.buffer()
    for i, a in enumerate(inputs):
        buf.set_arg(i, memoryview(a))
    for i, a in enumerate(outputs):
        buf.set_res(i, memoryview(a))
    return buf, trigger


class StepFunction:
    """``network_step`` through ``Function.buffer()`` on preallocated arrays.

    Write the inputs into :attr:`x`, :attr:`sensors`, :attr:`events` and :attr:`p` (in place:
    ``step.sensors[:] = values``), call :meth:`step`, read :attr:`excitation` and
    :attr:`probes`; :meth:`step` leaves the new state in :attr:`x` (and in :attr:`x_next`).
    The arrays cannot be rebound: the compiled code holds raw pointers into them.
    """

    __slots__ = ("_arrays", "_buf", "_ibuf", "_itrigger", "_trigger", "net")

    def __init__(self, net: CompiledNetwork) -> None:
        lay = net.layout
        self.net = net
        self._arrays = {
            "x": np.zeros(lay.n_x), "sensors": np.zeros(len(lay.sensors)), "events": np.zeros(len(lay.events)),
            "p": np.zeros(len(lay.parameters)), "x_next": np.zeros(lay.n_x),
            "excitation": np.zeros(len(lay.motors)), "probes": np.zeros(len(lay.probes)),
        }
        a = self._arrays
        # the buffer keeps raw pointers into these arrays: they live as long as self does
        self._buf, self._trigger = bind(net.step, [a[k] for k in ("x", "sensors", "events", "p")],
                                        [a[k] for k in ("x_next", "excitation", "probes")])
        self._ibuf, self._itrigger = bind(net.init, [a["p"], a["sensors"]], [a["x"]])

    x = property(lambda self: self._arrays["x"], doc="state (write in place)")
    sensors = property(lambda self: self._arrays["sensors"], doc="sensor channels (write in place)")
    events = property(lambda self: self._arrays["events"], doc="event and gait-state flags (write in place)")
    p = property(lambda self: self._arrays["p"], doc="parameter vector (write in place)")
    x_next = property(lambda self: self._arrays["x_next"], doc="state after the last step")
    excitation = property(lambda self: self._arrays["excitation"], doc="muscle excitations of the last step")
    probes = property(lambda self: self._arrays["probes"], doc="CPG, reflex and balance inputs per motoneuron")

    def reset(self, p: np.ndarray, sensors: np.ndarray | None = None) -> np.ndarray:
        """Set the parameters and the initial state (delay lines filled with ``sensors``)."""
        self.p[:] = p
        if sensors is not None:
            self.sensors[:] = sensors
        self._itrigger()
        return self.x

    def step(self) -> None:
        """One control step; the new state replaces :attr:`x`."""
        self._trigger()
        np.copyto(self._arrays["x"], self._arrays["x_next"])
