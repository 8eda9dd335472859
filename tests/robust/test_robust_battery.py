"""The battery: every public function against every kind of bad or unusual input.

Each test runs over the table in specs.py (one row per public function); every
call goes through ``call_checked``, which also asserts the inputs are unchanged.
A clear error names the function, the argument, what was expected and what came.
"""

from __future__ import annotations

import re

import eigrot
import numpy as np
import pytest
from specs import (
    SPECS,
    assert_matches,
    call_checked,
    core_str,
    expected_shapes,
    inputs,
    outputs,
    param,
    result_dtype,
)

RNG_SEED = 20240601


@pytest.fixture
def rng():
    return np.random.default_rng(RNG_SEED)


def _with(arrays, i, x):
    a = list(arrays)
    a[i] = x
    return a


def arg_params(pred=lambda s, a: True):
    """(spec, index of an array argument) pairs."""
    out = []
    for p in param():
        s = p.values[0]
        for i, a in enumerate(s.args):
            if pred(s, a):
                out.append(pytest.param(s, i, id=f"{s.name}-{a.name}", marks=p.marks))
    return out


def shape_str(shape):
    return str(tuple(shape))


# ---------------------------------------------------------------------------
# The table covers the whole public API.


def test_table_covers_public_api():
    public = {
        n for n in eigrot.__all__
        if callable(getattr(eigrot, n)) and not isinstance(getattr(eigrot, n), type)
    }
    not_array_functions = {"get_include", "get_cmake_dir"}  # paths for C++ users
    not_array_functions |= {"random_quat"}  # takes a shape: tests/test_statistics.py
    missing = public - {s.name for s in SPECS} - not_array_functions
    assert not missing, f"public functions without a row in specs.py: {sorted(missing)}"


# ---------------------------------------------------------------------------
# Shapes


@pytest.mark.parametrize("spec,i", arg_params(lambda s, a: len(a.core) > 0))
def test_wrong_trailing_shape(spec, i, rng):
    a = spec.args[i]
    good = inputs(spec, (2,), rng)
    bad_core = (*a.core[:-1], a.core[-1] + 1)
    bad = np.ones((2, *bad_core))
    with pytest.raises(ValueError) as e:
        call_checked(spec, *_with(good, i, bad))
    msg = str(e.value)
    assert msg.startswith(spec.name + ":"), msg
    assert f"'{a.name}'" in msg, msg
    assert core_str(a.core) in msg, msg
    assert shape_str(bad.shape) in msg, msg


@pytest.mark.parametrize("spec,i", arg_params(lambda s, a: len(a.core) > 0))
@pytest.mark.parametrize("ndim", [0, 1], ids=["0d", "too-few-dims"])
def test_too_few_dimensions(spec, i, ndim, rng):
    a = spec.args[i]
    good = inputs(spec, (), rng)
    bad = np.float64(1.0) if ndim == 0 else np.ones(a.core[-1])
    if ndim == 1 and len(a.core) == 1:
        bad = np.ones(a.core[0] - 1)
    with pytest.raises(ValueError) as e:
        call_checked(spec, *_with(good, i, bad))
    msg = str(e.value)
    assert msg.startswith(spec.name + ":") and f"'{a.name}'" in msg, msg
    assert core_str(a.core) in msg and shape_str(np.shape(bad)) in msg, msg


@pytest.mark.parametrize("spec", param(pred=lambda s: len(s.args) > 1))
def test_shapes_that_do_not_broadcast(spec, rng):
    # (further arguments, e.g. quat_slerp's t, as one element: they broadcast)
    a = [inputs(spec, (3,), rng)[0], inputs(spec, (5,), rng)[1], *inputs(spec, (1,), rng)[2:]]
    with pytest.raises(ValueError) as e:
        call_checked(spec, *a)
    msg = str(e.value)
    assert msg.startswith(spec.name + ":") and "broadcast" in msg, msg
    for arg in spec.args:
        assert f"'{arg.name}'" in msg, msg
    assert "(3,)" in msg and "(5,)" in msg, msg


@pytest.mark.parametrize("spec", param(pred=lambda s: len(s.args) > 1))
def test_broadcasting(spec, rng):
    a = [inputs(spec, (3, 1), rng)[0], inputs(spec, (1, 4), rng)[1], *inputs(spec, (1, 1), rng)[2:]]
    res = call_checked(spec, *a)
    full = [np.broadcast_to(x, (3, 4, *arg.core)) for x, arg in zip(a, spec.args)]
    for o, shp in zip(outputs(res, spec), expected_shapes(spec, (3, 4))):
        assert o.shape == shp
    assert_matches(spec, full, res, 1e-9)
    # and one element against many
    b = [a[0][0, 0], a[1], *a[2:]]
    res = call_checked(spec, *b)
    for o, shp in zip(outputs(res, spec), expected_shapes(spec, (1, 4))):
        assert o.shape == shp


@pytest.mark.parametrize("spec", param())
@pytest.mark.parametrize("batch", [(0,), (2, 0), (0, 3)], ids=str)
def test_empty_batch(spec, batch, rng):
    res = call_checked(spec, *inputs(spec, batch, rng))
    for o, shp in zip(outputs(res, spec), expected_shapes(spec, batch)):
        assert isinstance(o, np.ndarray) and o.shape == shp
        assert o.dtype == result_dtype(spec, False) or o.shape == ()


@pytest.mark.parametrize("spec", param())
def test_single_in_single_out(spec, rng):
    res = call_checked(spec, *inputs(spec, (), rng))
    for o, core in zip(outputs(res, spec), spec.out):
        assert np.shape(o) == core
        if core == ():
            assert np.ndim(o) == 0


@pytest.mark.parametrize("spec", param())
def test_nested_lists(spec, rng):
    x = inputs(spec, (2,), rng)
    res = call_checked(spec, *[v.tolist() for v in x])
    ref = call_checked(spec, *x)
    for o, r in zip(outputs(res, spec), outputs(ref, spec)):
        assert o.dtype == r.dtype
        np.testing.assert_array_equal(o, r)


# ---------------------------------------------------------------------------
# Things that are not arrays of real numbers


def _ragged(core):
    if len(core) == 0:
        return [[1.0], [1.0, 2.0]]
    row = [1.0] * core[-1]
    if len(core) == 1:
        return [row, row[:-1]]
    return [[row] * core[0], [row] * (core[0] - 1) + [row[:-1]]]


BAD_TYPES = {
    "None": (None, TypeError, "None"),
    "str": ("abc", TypeError, "string"),
    "bytes": (b"abc", TypeError, "string"),
    "complex": (None, TypeError, "complex"),
    "object": (None, TypeError, "object"),
    "object-list": (None, TypeError, "object"),
    "str-array": (None, TypeError, "dtype"),
    "datetime": (None, TypeError, "dtype"),
    "dict": ({"a": 1}, (TypeError, ValueError), ""),
    "ragged": (None, ValueError, "could not be read"),
}


@pytest.mark.parametrize("spec,i", arg_params())
@pytest.mark.parametrize("kind", list(BAD_TYPES))
def test_not_real_numbers(spec, i, kind, rng):
    a = spec.args[i]
    good = inputs(spec, (2,), rng)
    bad, exc, what = BAD_TYPES[kind]
    shape = (2, *a.core)
    if kind == "complex":
        bad = np.ones(shape, complex)
    elif kind == "object":
        bad = np.ones(shape, object)
    elif kind == "object-list":
        bad = np.full(shape, 1.0).tolist()
        flat = bad
        while isinstance(flat[-1], list):
            flat = flat[-1]
        flat[-1] = None
    elif kind == "str-array":
        bad = np.full(shape, "1.0")
    elif kind == "datetime":
        bad = np.zeros(shape, "datetime64[s]")
    elif kind == "ragged":
        bad = _ragged(a.core)
    with pytest.raises(exc) as e:
        call_checked(spec, *_with(good, i, bad))
    msg = str(e.value)
    assert msg.startswith(spec.name + ":"), msg
    assert f"'{a.name}'" in msg, msg
    assert what in msg, msg


# ---------------------------------------------------------------------------
# dtypes


INT_LIKE = [np.bool_, np.int8, np.uint8, np.int16, np.int32, np.int64, np.uint64]


@pytest.mark.parametrize("spec", param())
@pytest.mark.parametrize("dt", INT_LIKE, ids=lambda d: np.dtype(d).name)
def test_integer_and_bool_become_float64(spec, dt, rng):
    x = [np.clip(np.round(v * 3), -1 if dt in (np.uint8, np.uint64, np.bool_) else -9, 9)
         for v in inputs(spec, (4,), rng)]
    if dt in (np.uint8, np.uint64, np.bool_):
        x = [np.abs(v) for v in x]
    x = [v.astype(dt) for v in x]
    x64 = [v.astype(np.float64) for v in x]
    try:
        ref = spec.call(*x64)
    except ValueError:  # e.g. a zero quaternion drawn: then both must refuse
        with pytest.raises(ValueError):
            call_checked(spec, *x)
        return
    res = call_checked(spec, *x)
    for o, r in zip(outputs(res, spec), outputs(ref, spec)):
        assert o.dtype == r.dtype == result_dtype(spec, False)
        np.testing.assert_array_equal(o, r)


@pytest.mark.parametrize("spec", param())
@pytest.mark.parametrize("dt,f32", [(np.float16, True), (np.float32, True),
                                    (np.float64, False), (np.longdouble, False)],
                         ids=["float16", "float32", "float64", "longdouble"])
def test_float_dtypes(spec, dt, f32, rng):
    x = [v.astype(dt) for v in inputs(spec, (4,), rng)]
    conv = [v.astype(np.float32 if f32 else np.float64) for v in x]
    kw = {}
    if dt == np.float16 and spec.refuses == "not_rotation":
        # float16 rounding (~5e-4) is beyond the documented 1e-4 check tolerance
        with pytest.raises(ValueError, match="not a rotation matrix"):
            call_checked(spec, *x)
        kw = {"check": False}
    res = call_checked(spec, *x, **kw)
    ref = call_checked(spec, *conv, **kw)
    for o, r in zip(outputs(res, spec), outputs(ref, spec)):
        assert o.dtype == result_dtype(spec, f32)
        np.testing.assert_array_equal(o, r)
    # float32 results are float32 roundings of the float64 results
    tol = 2e-5 if f32 else 1e-12
    if dt == np.float16 and spec.ref is None:  # verified against the float16-rounded input
        tol = 2e-3
    assert_matches(spec, [v.astype(np.float64) for v in x], res, tol)


@pytest.mark.parametrize("spec", param(pred=lambda s: len(s.args) > 1))
def test_mixed_precision(spec, rng):
    x = inputs(spec, (3,), rng)
    a = [x[0].astype(np.float32), x[1], *x[2:]]
    for o in outputs(call_checked(spec, *a), spec):
        assert o.dtype == result_dtype(spec, False)
    b = [v.astype(np.float32) for v in x]
    for o in outputs(call_checked(spec, *b), spec):
        assert o.dtype == result_dtype(spec, True)


@pytest.mark.parametrize("spec", param(pred=lambda s: any(a.core == () for a in s.args)))
def test_python_scalar_keeps_float32(spec, rng):
    x = inputs(spec, (3,), rng)
    a = [v.astype(np.float32) if arg.core else 0.5 for v, arg in zip(x, spec.args)]
    for o in outputs(call_checked(spec, *a), spec):
        # float32 when some array argument is float32 (dji_gimbal_to_ypr has none)
        assert o.dtype == result_dtype(spec, any(arg.core for arg in spec.args))


# ---------------------------------------------------------------------------
# Memory layouts: the same numbers whatever the layout.


def layouts(x: np.ndarray):
    """Views and copies of x (batch shape (4, 3) at least) in unusual layouts."""
    out = {}
    out["big-endian"] = x.astype(x.dtype.newbyteorder(">"))
    out["little-endian-explicit"] = x.astype(x.dtype.newbyteorder("<"))
    out["fortran"] = np.asfortranarray(x)
    big = np.repeat(x, 2, axis=0)
    out["non-contiguous"] = big[::2]
    out["negative-strides"] = x[::-1].copy()[::-1]
    t = np.ascontiguousarray(np.swapaxes(x, 0, 1))
    out["transposed-view"] = np.swapaxes(t, 0, 1)
    ro = x.copy()
    ro.setflags(write=False)
    out["read-only"] = ro
    raw = np.zeros(x.nbytes + 1, np.uint8)
    un = np.frombuffer(raw.data, dtype=x.dtype, count=x.size, offset=1).reshape(x.shape)
    un = un.view()
    un.flags.writeable = True if un.base.flags.writeable else False
    un[...] = x
    out["unaligned"] = un
    if x.ndim >= 2:
        cs = np.zeros((*x.shape[:-1], x.shape[-1] * 2), x.dtype)
        cs[..., ::2] = x
        out["strided-core"] = cs[..., ::2]
    out["broadcast-view"] = np.broadcast_to(x[:1], x.shape)
    return out


LAYOUT_NAMES = list(layouts(np.zeros((4, 3, 3))))


@pytest.mark.parametrize("spec", param())
@pytest.mark.parametrize("layout", LAYOUT_NAMES)
@pytest.mark.parametrize("dt", [np.float64, np.float32], ids=["f64", "f32"])
def test_layouts_give_identical_results(spec, layout, dt, rng):
    x = [v.astype(dt) for v in inputs(spec, (4, 3), rng)]
    for i in range(len(x)):
        lay = layouts(x[i])
        if layout not in lay:
            continue
        y = list(x)
        y[i] = lay[layout]
        contiguous = [np.ascontiguousarray(v, dtype=np.dtype(dt)) for v in y]
        res = call_checked(spec, *y)
        ref = call_checked(spec, *contiguous)
        for o, r in zip(outputs(res, spec), outputs(ref, spec)):
            assert o.dtype == r.dtype
            np.testing.assert_array_equal(o, r)


# ---------------------------------------------------------------------------
# out=


def _out_for(spec, batch, f32=False):
    return np.empty(expected_shapes(spec, batch)[0], result_dtype(spec, f32))


@pytest.mark.parametrize("spec", param(pred=lambda s: s.takes_out))
def test_out_correct(spec, rng):
    x = inputs(spec, (5,), rng)
    ref = call_checked(spec, *x)
    out = _out_for(spec, (5,))
    res = call_checked(spec, *x, out=out)
    assert res is out
    np.testing.assert_array_equal(out, ref)
    # a single rotation into a 0-d out= gives that array back
    out0 = _out_for(spec, ())
    res0 = call_checked(spec, *[v[0] for v in x], out=out0)
    assert res0 is out0
    np.testing.assert_array_equal(out0, ref[0])


def _bad_outs(spec, batch):
    good = _out_for(spec, batch)
    shp = good.shape
    wrong_dt = np.float32 if good.dtype != np.float32 else np.float64
    ro = good.copy()
    ro.setflags(write=False)
    strided = np.empty((*shp[:-1], shp[-1] * 2) if shp else (2,), good.dtype)
    strided = strided[..., ::2] if shp else strided[:1].reshape(())
    bad = {
        "shape-more": (np.empty((*shp, 1), good.dtype), "shape"),
        "shape-less": (np.empty(shp[1:], good.dtype), "shape"),
        "shape-batch": (np.empty((shp[0] + 1, *shp[1:]), good.dtype), "shape"),
        "dtype": (np.empty(shp, wrong_dt), "dtype"),
        "dtype-int": (np.empty(shp, np.int64), "dtype"),
        "read-only": (ro, "writeable"),
        "fortran": (np.asfortranarray(np.empty(shp, good.dtype)), "C-contiguous"),
        "strided": (strided, "C-contiguous"),
        "big-endian": (np.empty(shp, good.dtype.newbyteorder(">")), "byte order"),
        "list": (good.tolist(), "ndarray"),
    }
    if good.dtype == bool:
        del bad["big-endian"]  # bool has no byte order
    if len(shp) < 2:
        del bad["fortran"]  # a 1-d Fortran array is C-contiguous too
    return bad


@pytest.mark.parametrize("spec", param(pred=lambda s: s.takes_out))
@pytest.mark.parametrize("kind", ["shape-more", "shape-less", "shape-batch", "dtype", "dtype-int",
                                  "read-only", "fortran", "strided", "big-endian", "list"])
def test_out_wrong(spec, kind, rng):
    x = inputs(spec, (5,), rng)
    bad = _bad_outs(spec, (5,))
    if kind not in bad:
        pytest.skip("not applicable")
    out, what = bad[kind]
    before = np.array(out, copy=True)
    with pytest.raises(ValueError) as e:
        call_checked(spec, *x, out=out)
    msg = str(e.value)
    assert msg.startswith(spec.name + ":") and "out=" in msg and what in msg, msg
    np.testing.assert_array_equal(np.asarray(out), before)  # a refused out= is untouched
    if "dtype" in kind or "shape" in kind:
        assert "float" in msg or "bool" in msg or "(" in msg, msg


def _same_shape_args(spec):
    """Indices of array arguments whose core equals the output core (in-place candidates)."""
    return [i for i, a in enumerate(spec.args) if a.core == spec.out[0]]


@pytest.mark.parametrize("spec", param(pred=lambda s: s.takes_out and not s.out_bool))
def test_out_aliases_input(spec, rng):
    """out= that is an input, a shifted view of one, or overlaps a broadcast one."""
    x = inputs(spec, (6,), rng)
    ref = spec.call(*x)
    for i in _same_shape_args(spec):
        # exactly the input: in place
        y = [v.copy() for v in x]
        res = spec.call(*y, out=y[i])
        assert res is y[i]
        np.testing.assert_array_equal(res, ref)
        # shifted overlap: inputs x[i][1:], out = storage of x[i][:-1] (same buffer)
        buf = np.concatenate([x[i], x[i][:1]])
        y = list(x)
        y[i] = buf[1:]
        expect = spec.call(*[v[:] if j != i else buf[1:].copy() for j, v in enumerate(y)])
        res = spec.call(*y, out=buf[:-1])
        np.testing.assert_array_equal(res, expect)
    # an output that contains a broadcast (single-element) input
    if len(spec.args) > 1:
        for i in range(len(spec.args)):
            big = _out_for(spec, (6,))
            if spec.args[i].core != spec.out[0]:
                continue
            big[0] = x[i][0]
            y = list(x)
            y[i] = big[0]
            expect = spec.call(*[v.copy() for v in y])
            res = spec.call(*y, out=big)
            np.testing.assert_array_equal(res, expect)


def test_bool_out_viewing_input_bytes():
    """is_rotation_matrix writing bools into the bytes of its own input."""
    M = np.stack([np.eye(3)] * 16)
    expect = eigrot.is_rotation_matrix(M.copy())
    out = M.view(np.bool_).reshape(-1)[:16]
    res = eigrot.is_rotation_matrix(M, out=out)
    np.testing.assert_array_equal(res, expect)


# ---------------------------------------------------------------------------
# Keyword arguments


@pytest.mark.parametrize("spec", param(pred=lambda s: s.has_check))
def test_check_values(spec, rng):
    x = inputs(spec, (3,), rng)
    for c in (True, False, np.True_, np.False_, 1, 0):
        call_checked(spec, *x, check=c)
    with pytest.raises(TypeError):
        call_checked(spec, *x, check="no")


def test_is_rotation_matrix_atol():
    with pytest.raises(ValueError, match=r"is_rotation_matrix: argument 'atol' must be >= 0"):
        eigrot.is_rotation_matrix(np.eye(3), atol=-1)
    with pytest.raises(ValueError, match=r"atol"):
        eigrot.is_rotation_matrix(np.eye(3), atol=float("nan"))
    with pytest.raises(TypeError):
        eigrot.is_rotation_matrix(np.eye(3), atol="big")
    assert eigrot.is_rotation_matrix(np.eye(3) * 2, atol=float("inf"))


BAD_AXES = ["w", "", "xy", "xx", " x", "x ", "1", None, 0, 1.0, b"x", ["x"], ("x",),
            np.array("x"), "\u0445"]  # the last is Cyrillic ha


@pytest.mark.parametrize("axis", BAD_AXES, ids=repr)
def test_elementary_matrix_bad_axis(axis):
    with pytest.raises((ValueError, TypeError)) as e:
        eigrot.elementary_matrix(axis, 0.5)
    msg = str(e.value)
    assert msg.startswith("elementary_matrix:") and "'axis'" in msg, msg
    assert "'x', 'y' or 'z'" in msg, msg


@pytest.mark.parametrize("axis", ["x", "y", "z", "X", "Y", "Z"])
def test_elementary_matrix_axes(axis):
    from specs import elementary

    t = np.linspace(-4, 4, 7)
    np.testing.assert_allclose(eigrot.elementary_matrix(axis, t), elementary(axis.lower(), t),
                               atol=1e-15)
    np.testing.assert_allclose(eigrot.elementary_matrix(axis, t, passive=True),
                               elementary(axis.lower(), t, passive=True), atol=1e-15)


# ---------------------------------------------------------------------------
# Euler rows: sequences and gimbal= (skipped until eigrot has them)

BAD_SEQS = ["xxz", "xyzw", "XyZ", "", "xy", "abc", "x y", "XYZ ", "zzz", "xyx\x00"]


def _seq_params():
    return param(pred=lambda s: s.seq)


@pytest.mark.parametrize("spec", _seq_params())
@pytest.mark.parametrize("seq", BAD_SEQS, ids=repr)
def test_bad_sequence(spec, seq, rng):
    if len(seq) == spec.args[0].core[-1] < 3 and seq.isalpha():
        pytest.skip(f"{seq!r} is a valid short sequence for {len(seq)} angles (scipy's 'XY')")
    x = inputs(spec, (2,), rng)
    bad = spec.with_(after=(seq,))
    with pytest.raises(ValueError) as e:
        call_checked(bad, *x)
    msg = str(e.value)
    assert msg.startswith(spec.name + ":") and "seq" in msg, msg
    assert repr(seq) in msg or seq in msg, msg


@pytest.mark.parametrize("spec", _seq_params())
@pytest.mark.parametrize("seq", [None, 3, b"xyz", ["x", "y", "z"]], ids=repr)
def test_sequence_not_a_string(spec, seq, rng):
    x = inputs(spec, (2,), rng)
    with pytest.raises((TypeError, ValueError)) as e:
        call_checked(spec.with_(after=(seq,)), *x)
    assert str(e.value).startswith(spec.name + ":") and "seq" in str(e.value)


@pytest.mark.parametrize("spec", param(pred=lambda s: s.gimbal))
@pytest.mark.parametrize("gimbal", ["", "WARN", "warning", "error", None, True, 0],
                         ids=repr)
def test_bad_gimbal(spec, gimbal, rng):
    x = inputs(spec, (2,), rng)
    with pytest.raises((ValueError, TypeError)) as e:
        call_checked(spec, *x, gimbal=gimbal)
    msg = str(e.value)
    assert msg.startswith(spec.name + ":") and "gimbal" in msg, msg
    assert re.search("warn.*raise.*ignore|ignore.*warn", msg), msg


@pytest.mark.parametrize("spec", param(pred=lambda s: s.gimbal))
def test_gimbal_lock_modes(spec):
    """At exact gimbal lock: 'raise' raises GimbalLockError, 'warn' warns once."""
    seq = spec.after[0] if spec.after else "XYZ"  # opk: middle angle phi about y
    if seq[0].lower() == seq[2].lower():  # proper Euler: locked at middle 0
        M = np.stack([np.eye(3)] * 3)
    else:  # Tait-Bryan: locked at middle +-90 deg about the middle axis
        M = eigrot.elementary_matrix(seq[1].lower(), np.full(3, np.pi / 2))
    x = [M] if spec.args[0].kind == "matrix" else [eigrot.matrix_to_quat(M)]
    with pytest.warns(eigrot.GimbalLockWarning):
        call_checked(spec, *x, gimbal="warn")
    with pytest.raises(eigrot.GimbalLockError):
        call_checked(spec, *x, gimbal="raise")


# ---------------------------------------------------------------------------
# degrees=True keeps the dtype contract and the precision


DEG_SPECS = ["axis_angle_to_matrix", "axis_angle_to_quat", "rotvec_to_matrix", "rotvec_to_quat",
             "elementary_matrix"]


@pytest.mark.parametrize("spec", param(pred=lambda s: s.name in DEG_SPECS))
@pytest.mark.parametrize("dt", [np.int8, np.int16, np.bool_, np.float16, np.float32,
                                np.float64], ids=lambda d: np.dtype(d).name)
def test_degrees_dtype_and_precision(spec, dt, rng):
    """np.deg2rad alone computes int8/bool/float16 in float16: 90 degrees came
    out as 1.5703 rad (cos = 4.8e-4 instead of 6e-17) and ints gave float32."""
    x = inputs(spec, (4,), rng)
    i = len(spec.args) - 1  # the angle (or rotation vector) argument
    deg = np.round(np.rad2deg(x[i])).clip(-120, 120).astype(dt)
    res = call_checked(spec, *_with(x, i, deg), degrees=True)
    rad = np.deg2rad(deg.astype(np.float32 if dt in (np.float16, np.float32) else np.float64))
    ref = call_checked(spec, *_with(x, i, rad))
    for o, r in zip(outputs(res, spec), outputs(ref, spec)):
        assert o.dtype == r.dtype
        np.testing.assert_allclose(o, r, rtol=0, atol=1e-6 if r.dtype == np.float32 else 1e-15)


def test_degrees_scalar_kinds_keep_dtype():
    ax32 = np.ones(3, np.float32)
    for angle in (90, 90.0, np.float64(90)):  # weak scalars: float32 stays float32
        assert eigrot.axis_angle_to_quat(ax32, angle, degrees=True).dtype == np.float32
    for angle in (np.array(90.0), np.array([90.0]), [90.0]):  # arrays decide: float64
        assert eigrot.axis_angle_to_quat(ax32, angle, degrees=True).dtype == np.float64
    c = np.cos(np.pi / 2)
    assert eigrot.elementary_matrix("x", np.int8(90), degrees=True)[1, 1] == c


@pytest.mark.parametrize("bad", [None, "90", [[1.0], [1.0, 2.0]], np.ones(2, complex)], ids=repr)
def test_degrees_bad_input_errors_name_the_function(bad):
    with pytest.raises((TypeError, ValueError), match=r"^axis_angle_to_matrix: argument 'angle'"):
        eigrot.axis_angle_to_matrix([1.0, 0, 0], bad, degrees=True)
