"""Fuzz harness for the bindings (eigrot._core through the public API).

Each input drives one call: a function from the table in specs.py, and for
each argument a value built from the fuzzer's bytes: arrays of any dtype
(floats, ints, bool, complex, object, strings, big-endian), any shape
(right, wrong, empty, 0-d, broadcastable or not), any layout (Fortran,
negative strides, non-contiguous, read-only, unaligned), or non-arrays
(None, str, ragged lists, dicts), plus random out=, check=, axis, seq and
gimbal arguments. A call may raise TypeError, ValueError, MemoryError or
eigrot's GimbalLockError/Warning; anything else, a modified input, a crash or a
hang is a finding.

Run:  python tests/robust/fuzz_bindings.py -max_total_time=60   (atheris)
      python tests/robust/fuzz_bindings.py --hypothesis 60      (no atheris)
"""

from __future__ import annotations

import os
import sys
import warnings

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

DTYPES = [np.float64, np.float32, np.float16, np.longdouble, np.int8, np.int64, np.uint16,
          np.bool_, np.complex128, np.dtype(">f8"), np.dtype(">f4"), np.dtype("<f8"), object,
          "U3", "datetime64[s]"]
WEIRD = [None, "xyz", b"ab", {"a": 1}, [[1.0, 2.0], [3.0]], [1, None, 3, 4], 3.5, 7, True,
         float("nan"), np.float64(np.inf), [], ()]
SPECIALS = [0.0, -0.0, 1.0, -1.0, np.nan, np.inf, -np.inf, 1e300, -1e300, 5e-324, 1e-310,
            np.pi, 1e-8, 65504.0, 3.4e38]
STRINGS = ["x", "y", "z", "X", "", "xyz", "XYZ", "xxz", "xyzw", "XyZ", "zyz", "ZXZ", "w",
           "warn", "raise", "ignore", "WARN", "\x00", "\u0445yz"]


class Source:
    """Decisions from the fuzzer's bytes (a small FuzzedDataProvider: the same
    harness runs under atheris and under the hypothesis fallback). Exhausted
    input reads as zeros."""

    def __init__(self, data: bytes):
        self.data = data
        self.pos = 0

    def _take(self, n):
        b = self.data[self.pos:self.pos + n]
        self.pos += n
        return b.ljust(n, b"\0")

    def int(self, lo, hi):
        span = hi - lo + 1
        return lo + int.from_bytes(self._take(2 if span > 256 else 1), "little") % span

    def pick(self, seq):
        return seq[self.int(0, len(seq) - 1)]

    def floats(self, n):
        out = []
        for _ in range(n):
            if self.int(0, 3) == 0:
                out.append(self.pick(SPECIALS))
            else:
                out.append(float(np.frombuffer(self._take(8), np.float64)[0]))
        return out


def build_array(src, core, batch):
    if src.int(0, 15) == 0:
        return src.pick(WEIRD)
    shape = list(batch) + list(core)
    r = src.int(0, 9)
    if r == 0 and shape:  # wrong trailing dimension
        shape[-1] = src.int(0, 5)
    elif r == 1:  # drop or add a dimension
        shape = shape[1:] if shape and src.int(0, 1) else [src.int(0, 3)] + shape
    n = int(np.prod(shape)) if shape else 1
    vals = src.floats(min(n, 64))
    flat = np.resize(np.array(vals or [0.0], dtype=np.float64), n)
    dt = np.dtype(src.pick(DTYPES))
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            a = flat.astype(dt).reshape(shape)
        except (ValueError, TypeError, OverflowError):
            a = flat.reshape(shape)
    lay = src.int(0, 7)
    if lay == 1:
        a = np.asfortranarray(a)
    elif lay == 2 and a.ndim:
        a = a[::-1].copy()[::-1]
    elif lay == 3 and a.ndim:
        a = np.repeat(a, 2, axis=0)[::2]
    elif lay == 4:
        a = a.copy()
        a.setflags(write=False)
    elif lay == 5 and a.ndim and a.dtype != object:
        raw = np.zeros(a.nbytes + 1, np.uint8)
        u = np.frombuffer(raw.data, dtype=a.dtype, count=a.size, offset=1).reshape(a.shape)
        u[...] = a
        a = u
    elif lay == 6:
        a = a.tolist() if a.dtype != object else a
    return a


def one_call(data: bytes):
    from specs import available

    src = Source(data)
    specs = available()
    spec = src.pick(specs)
    ndim = src.int(0, 3)
    batch = [src.int(0, 4) for _ in range(ndim)]
    args = []
    for a in spec.args:
        b = [d if src.int(0, 2) else 1 for d in batch]
        args.append(build_array(src, a.core, b[src.int(0, len(b)) if b else 0:]))
    kw = {}
    if spec.takes_out and src.int(0, 2) == 0:
        shape = [src.int(0, 4) for _ in range(src.int(0, 3))] + list(spec.out[0])
        dt = src.pick([np.float64, np.float32, np.bool_, np.int32, np.dtype(">f8")])
        o = np.zeros(shape, dt)
        if src.int(0, 3) == 0:
            o.setflags(write=False)
        kw["out"] = o if src.int(0, 5) else args[0]  # sometimes out= aliases an input
    if spec.has_check and src.int(0, 1):
        kw["check"] = src.pick([True, False, None, 0, 1, "no"])
    if spec.gimbal and src.int(0, 1):
        kw["gimbal"] = src.pick(STRINGS + [None, 3])
    if spec.name == "is_rotation_matrix" and src.int(0, 1):
        kw["atol"] = src.pick([0.0, 1e-6, -1.0, np.nan, np.inf, "a", None])
    before, after = list(spec.before), list(spec.after)
    if before and src.int(0, 2) == 0:
        before = [src.pick(STRINGS + [None, 0, b"x"])]
    if after and src.int(0, 2) == 0:
        after = [src.pick(STRINGS + [None, 0, b"x"])]
    for name in ("degrees", "passive"):
        if src.int(0, 4) == 0:
            kw[name] = src.pick([True, False])
    snaps = [(a, a.copy()) for a in args if isinstance(a, np.ndarray)
             and a is not kw.get("out")]
    f = spec.func  # (photogrammetry rows: a subpackage)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            f(*before, *args, *after, **kw)
        except (TypeError, ValueError, MemoryError):
            pass
    for a, c in snaps:
        if a.tobytes() != c.tobytes():  # bitwise (NaN, NaT and -0.0 included)
            raise AssertionError(f"{spec.name} modified an input")


def main():
    if len(sys.argv) >= 2 and sys.argv[1] == "--hypothesis":
        return hypothesis_main(float(sys.argv[2]) if len(sys.argv) > 2 else 60)
    import atheris
    import numpy  # noqa: F401  (imported before: not instrumented)

    with atheris.instrument_imports():
        import eigrot  # noqa: F401
        import specs  # noqa: F401
    # Coverage feedback from the Python side (this harness, the table, eigrot's
    # wrappers); the C++ extension is not instrumented, so this steers the
    # harness through its branches (dtypes, layouts, wrong shapes, keywords).
    g = globals()
    for name in ("one_call", "build_array"):
        g[name] = atheris.instrument_func(g[name])
    for name in ("int", "pick", "floats"):
        setattr(Source, name, atheris.instrument_func(getattr(Source, name)))
    atheris.Setup(sys.argv, one_call)
    atheris.Fuzz()


def hypothesis_main(seconds):
    """Fallback without atheris: random bytes from hypothesis drive the same harness."""
    import time

    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    deadline = time.monotonic() + seconds
    count = [0]

    @settings(max_examples=300, deadline=None, database=None,
              suppress_health_check=list(HealthCheck))
    @given(st.binary(min_size=0, max_size=512))
    def run(data):
        count[0] += 1
        one_call(data)

    while time.monotonic() < deadline:
        run()  # a failure raises with hypothesis' shrunk, reproducible input
    print(f"hypothesis fuzz: {count[0]} calls in {seconds:g} s, no failures")


if __name__ == "__main__":
    main()
