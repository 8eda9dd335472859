"""The AVX2 copy of the kernels gives the portable build's results bit for bit.

The extension runs its batch kernels from a copy compiled for AVX2 when the
CPU has it (cpp/bindings/simd.hpp) and from the portable SSE2 build
otherwise. Both must compute exactly the same IEEE operations, so every
public function is run on both paths on the same inputs, valid and awkward
(NaN, inf, huge, tiny, zero, half turns, gimbal lock), float64 and float32,
and the outputs are compared byte for byte (and errors message for message).
"""

from __future__ import annotations

import os
import subprocess
import sys
import warnings

import numpy as np
import pytest
from eigrot import _core
from specs import inputs, outputs, param, random_rotations

HAS_AVX2 = True
try:
    _core._set_simd(_core._simd())
    _core._set_simd("avx2")
except ValueError:
    HAS_AVX2 = False
finally:
    _DEFAULT = _core._simd()

needs_avx2 = pytest.mark.skipif(not HAS_AVX2, reason="no AVX2 on this CPU (or build)")

N = 16 * 37 + 13  # many blocks of 16 and a partial one


def _awkward(spec, x, rng):
    """Mix special values into a copy of the inputs x (a few elements each)."""
    x = [v.copy() for v in x]
    n = x[0].shape[0]
    idx = rng.choice(n, size=40, replace=False)
    for i, arg in enumerate(spec.args):
        v = x[i]
        specials = [np.nan, np.inf, -np.inf, 0.0, -0.0, 1e300, -1e-300, 5e-324, 1e5, 3e7]
        for k, j in enumerate(idx[:20]):
            if arg.core:
                v[j].flat[k % v[j].size] = specials[k % len(specials)]
            else:
                v[j] = specials[k % len(specials)]
        if arg.kind in ("quat", "axis", "vec", "rotvec"):
            v[idx[20]] = 0.0  # zero quaternion / axis / vector
            v[idx[21]] = [1e-300] * v.shape[-1]
        if arg.kind == "matrix":
            v[idx[20]] = np.diag([1.0, -1.0, -1.0])  # half turn
            v[idx[21]] = np.diag([-1.0, 1.0, -1.0])
            v[idx[22]] = np.array([[0.0, 0, 1], [0, 1, 0], [-1, 0, 0]])  # gimbal lock (xyz)
            v[idx[23]] = -np.eye(3)  # a reflection: no rotation
            v[idx[24]] = 2 * np.eye(3)
        if arg.kind in ("angles", "angle"):
            v[idx[25]] = np.pi / 2
            v[idx[26]] = -np.pi
    return x


def _run(spec, arrays, level, **kw):
    _core._set_simd(level)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return "ok", outputs(spec.call(*arrays, **kw), spec)
    except (ValueError, ArithmeticError) as e:
        return "error", (type(e).__name__, str(e))
    finally:
        _core._set_simd(_DEFAULT)


def _same(a, b, name):
    kind_a, va = a
    kind_b, vb = b
    assert kind_a == kind_b, f"{name}: generic {kind_a} {va!r}, avx2 {kind_b} {vb!r}"
    if kind_a == "error":
        assert va == vb
        return
    for x, y in zip(va, vb):
        x, y = np.asarray(x), np.asarray(y)
        assert x.dtype == y.dtype and x.shape == y.shape
        if x.dtype.kind == "f":  # NaN where NaN (its sign and payload mean nothing) ...
            nan = np.isnan(x)
            np.testing.assert_array_equal(nan, np.isnan(y), err_msg=f"{name}: NaN differs")
            x, y = x[~nan], y[~nan]
        # ... and every other value bit for bit (signed zeros included)
        assert x.tobytes() == y.tobytes(), (
            f"{name}: the AVX2 path differs from the portable one: "
            f"{x[x != y][:3]} vs {y[x != y][:3]}")


@needs_avx2
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("spec", param())
def test_avx2_equals_portable(spec, dtype):
    rng = np.random.default_rng(abs(hash(spec.name)) % 2**32)
    clean = inputs(spec, (N,), rng)
    if spec.args[0].kind == "matrix":  # also rotations near gimbal lock and near the identity
        clean[0][:50] = random_rotations(rng, (50,)) * 1e-9 + np.eye(3)
    for x in (clean, _awkward(spec, clean, rng)):
        with np.errstate(over="ignore"):
            x = [v.astype(dtype) for v in x]
        kws = [{}]
        if spec.has_check:
            kws.append({"check": False})
        for kw in kws:
            _same(_run(spec, x, "generic", **kw), _run(spec, x, "avx2", **kw), spec.name)
        # one rotation at a time goes through the same dispatch
        one = [v[3] for v in x]
        _same(_run(spec, one, "generic"), _run(spec, one, "avx2"), spec.name)


def test_simd_level_names():
    assert _core._simd() in ("generic", "avx2")
    with pytest.raises(ValueError, match=r"_set_simd: argument 'name' must be 'generic' or 'avx2'"):
        _core._set_simd("sse9")
    assert _core._simd() == _DEFAULT
    _core._set_simd("generic")
    try:
        assert _core._simd() == "generic"
    finally:
        _core._set_simd(_DEFAULT)


def test_environment_selects_portable_path():
    env = dict(os.environ, EIGROT_SIMD="generic")
    out = subprocess.run([sys.executable, "-c", "from eigrot import _core; print(_core._simd())"],
                         env=env, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "generic"


@needs_avx2
def test_avx2_is_the_default_where_available():
    env = {k: v for k, v in os.environ.items() if k != "EIGROT_SIMD"}
    out = subprocess.run([sys.executable, "-c", "from eigrot import _core; print(_core._simd())"],
                         env=env, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "avx2"


# ---------------------------------------------------------------------------
# Large outputs are written with streaming stores (batch/block.hpp's BlockWriter: at
# least 8 MiB): out= arrays, and fresh outputs once the bindings have
# populated their pages (batching.hpp's fresh_output_streaming; Linux >= 5.14,
# else plain stores). Only whole 64-byte lines are streamed; the first and
# last line of the output, which it may share with other data, get plain
# stores of its own bytes, and a block's last partial line is held back until
# the next block completes it. Whatever the output's offset within a line,
# the values must be those of plain stores (smaller outputs: the same call on
# chunks) and the bytes around the output untouched.


def _streamed(s):
    return s.takes_out and not s.out_bool and s.elementwise


# The writer's handling of lines (batch/block.hpp) depends on the scalars per element
# and the output's offset within a line, not on the function: every offset is tried on
# the first function of each output size, the aligned, numpy's and the worst-straddling on
# the others (each still runs its fresh, chunked and out= paths).
_ALL_OFFSETS: dict[int, str] = {}
for _p in param(pred=_streamed):
    _ALL_OFFSETS.setdefault(int(np.prod(_p.values[0].out[0], dtype=int)), _p.values[0].name)

# Inputs repeat a random block of this many elements (not a multiple of the kernels'
# 16-element blocks): generating millions of random rotations took longer than the calls.
_TILE = 4099


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("spec", param(pred=_streamed))
def test_streamed_out_equals_plain(spec, dtype):
    itemsize = np.dtype(dtype).itemsize
    scalars = int(np.prod(spec.out[0], dtype=int))
    per = scalars * itemsize
    n = (9 << 20) // per + 7  # over the 8 MiB threshold, and a partial last block
    rng = np.random.default_rng(3)
    x = [np.resize(v.astype(dtype), (n, *v.shape[1:])) for v in inputs(spec, (_TILE,), rng)]
    # (16-byte aligned outputs of whole blocks of doubles are streamed straight from
    # the block, at each of 0, 16, 32, 48 mod 64 by its own instance: block.hpp's
    # write_whole_block; numpy's large arrays start at 16)
    offsets = ((0, itemsize, 16, 32, 48, 48 + itemsize, 64 - itemsize)
               if _ALL_OFFSETS[scalars] == spec.name else (0, 16, 64 - itemsize))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        chunks = np.array_split(np.arange(n), 4)  # each below the threshold: plain stores
        plain = np.concatenate([spec.call(*[v[c[0]:c[-1] + 1] for v in x]) for c in chunks])
        _same(("ok", (plain,)), ("ok", (spec.call(*x),)), spec.name + " (fresh)")
        nbytes = n * per
        for off in offsets:
            buf = np.empty(nbytes + 256, np.uint8)
            start = (-buf.ctypes.data) % 64 + 64 + off  # off bytes into a line, 64 after buf
            buf[:] = 0xA5
            view = buf[start:start + nbytes].view(dtype).reshape((n, *spec.out[0]))
            got = spec.call(*x, out=view)
            assert got is view
            _same(("ok", (plain,)), ("ok", (got,)), f"{spec.name} (out= at {off} mod 64)")
            assert (buf[:start] == 0xA5).all() and (buf[start + nbytes:] == 0xA5).all(), (
                f"{spec.name}: bytes around an out= at {off} mod 64 overwritten")
