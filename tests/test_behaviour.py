"""Behaviour every function shares (design.md, "Behaviour every function shares"):
batch shapes and broadcasting, empty batches, single in -> single out, dtype
rules, memory layouts, ``out=``, errors, NaN, threads.

Each public function of the core capability is described once in SPECS (its
argument kinds and result shapes) and every rule is checked for all of them.
"""

from __future__ import annotations

import re
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import eigrot
import numpy as np
import pytest
import reference as ref

#: per-rotation (trailing) shape of each kind of argument
CORE = {"q": (4,), "v": (3,), "axis": (3,), "angle": (), "M": (3, 3)}

#: one value per kind that is exact in float16, ints and bools alike
#: (q: a quarter turn about x, unnormalised; M: the cyclic permutation, a rotation)
EXACT = {
    "q": [1, 1, 0, 0],
    "v": [1, 0, 1],
    "axis": [0, 1, 1],
    "angle": 1,
    "M": [[0, 0, 1], [1, 0, 0], [0, 1, 0]],
}


@dataclass
class Spec:
    name: str
    kinds: tuple            # argument kinds, in order
    result: object          # trailing shape of the result, or a tuple of them
    names: tuple = ()       # argument names as design.md gives them (None: not given)
    prefix: tuple = ()      # leading non-array arguments
    bool_result: bool = False
    extra: dict = field(default_factory=dict)

    @property
    def fn(self):
        return getattr(eigrot, self.name)

    @property
    def multi(self):
        return isinstance(self.result, tuple) and len(self.result) > 0 and \
            isinstance(self.result[0], tuple)

    def __call__(self, *args, **kw):
        return self.fn(*self.prefix, *args, **kw)

    def __repr__(self):
        return self.name


SPECS = [
    Spec("quat_multiply", ("q", "q"), (4,), ("p", "q")),
    Spec("quat_conjugate", ("q",), (4,), ("q",)),
    Spec("quat_inverse", ("q",), (4,), ("q",)),
    Spec("quat_norm", ("q",), (), ("q",)),
    Spec("quat_normalize", ("q",), (4,), ("q",)),
    Spec("quat_dot", ("q", "q"), (), ("p", "q")),
    Spec("quat_rotate", ("q", "v"), (3,), ("q", "v")),
    Spec("quat_to_matrix", ("q",), (3, 3), (None,)),
    Spec("matrix_to_quat", ("M",), (4,), (None,)),
    Spec("axis_angle_to_matrix", ("axis", "angle"), (3, 3), ("axis", "angle")),
    Spec("axis_angle_to_quat", ("axis", "angle"), (4,), ("axis", "angle")),
    Spec("matrix_to_axis_angle", ("M",), ((3,), ()), ("M",)),
    Spec("quat_to_axis_angle", ("q",), ((3,), ()), (None,)),
    Spec("rotvec_to_matrix", ("v",), (3, 3), (None,)),
    Spec("matrix_to_rotvec", ("M",), (3,), (None,)),
    Spec("rotvec_to_quat", ("v",), (4,), (None,)),
    Spec("quat_to_rotvec", ("q",), (3,), (None,)),
    Spec("elementary_matrix", ("angle",), (3, 3), ("angle",), prefix=("y",)),
    Spec("is_rotation_matrix", ("M",), (), ("M",), bool_result=True),
    Spec("orthonormalize", ("M",), (3, 3), ("M",)),
    Spec("wxyz_to_xyzw", ("q",), (4,), ("q",)),
    Spec("xyzw_to_wxyz", ("q",), (4,), ("q",)),
]
SINGLE_OUT = [s for s in SPECS if not s.multi]
TWO_ARGS = [s for s in SPECS if len(s.kinds) == 2]
#: functions that need a rotation from a quaternion (zero norm is an error)
NEEDS_ROTATION_Q = ["quat_inverse", "quat_normalize", "quat_rotate", "quat_to_matrix",
                    "quat_to_axis_angle", "quat_to_rotvec"]
MATRIX_TO = ["matrix_to_quat", "matrix_to_axis_angle", "matrix_to_rotvec"]


def by_name(name):
    return next(s for s in SPECS if s.name == name)


def sample(kind, rng, batch, dtype=np.float64):
    """Valid random data of one kind with the given batch shape."""
    n = int(np.prod(batch, dtype=int))
    if kind == "q":
        x = ref.random_quaternions(rng, n) * 1.7
    elif kind in ("v", "axis"):
        x = ref.random_unit_vectors(rng, n) * rng.uniform(0.5, 2.0, (n, 1))
    elif kind == "angle":
        x = rng.uniform(-3.0, 3.0, n)
    elif kind == "M":
        x = ref.random_rotations(rng, n) if n else np.zeros((0, 3, 3))
    else:  # pragma: no cover
        raise KeyError(kind)
    return np.asarray(x, dtype=dtype).reshape(tuple(batch) + CORE[kind])


def args_for(spec, rng, batch, dtype=np.float64):
    return [sample(k, rng, batch, dtype) for k in spec.kinds]


def results(spec, res):
    """The results of a call as a list of arrays."""
    return [np.asarray(r) for r in res] if spec.multi else [np.asarray(res)]


def trailing(spec):
    return list(spec.result) if spec.multi else [spec.result]


def assert_same(a, b, atol=1e-15):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    if a.dtype == np.bool_:
        np.testing.assert_array_equal(a, b)
    else:
        np.testing.assert_allclose(a, b, rtol=0, atol=atol)


# ---------------------------------------------------------------------------
# batches, single rotations, broadcasting
# ---------------------------------------------------------------------------

BATCHES = [(), (1,), (5,), (2, 3), (0,), (3, 0)]


@pytest.mark.parametrize("spec", SPECS, ids=repr)
@pytest.mark.parametrize("batch", BATCHES, ids=str)
def test_batch_shapes(spec, batch, rng):
    args = args_for(spec, rng, batch)
    outs = results(spec, spec(*args))
    for out, tr in zip(outs, trailing(spec)):
        assert out.shape == batch + tr
        assert out.dtype == (np.bool_ if spec.bool_result else np.float64)
    # each element of a batch is what the single call gives
    for idx in np.ndindex(*batch):
        single = results(spec, spec(*(a[idx] for a in args)))
        for out, s in zip(outs, single):
            assert_same(out[idx], s)


@pytest.mark.parametrize("spec", SPECS, ids=repr)
def test_single_in_single_out(spec, rng):
    res = spec(*args_for(spec, rng, ()))
    if spec.multi:
        assert isinstance(res, tuple) and len(res) == len(spec.result)
    for out, tr in zip(results(spec, res), trailing(spec)):
        assert out.shape == tr
    # Python lists and scalars are single rotations too
    res = spec(*(EXACT[k] for k in spec.kinds))
    for out, tr in zip(results(spec, res), trailing(spec)):
        assert out.shape == tr


BROADCAST = [((5, 1), (3,)), ((), (4,)), ((4,), ()), ((2, 1, 3), (5, 1)), ((0,), ()),
             ((1,), (0,)), ((2, 0), (1,))]


@pytest.mark.parametrize("spec", TWO_ARGS, ids=repr)
@pytest.mark.parametrize("shapes", BROADCAST, ids=str)
def test_broadcasting(spec, shapes, rng):
    a = sample(spec.kinds[0], rng, shapes[0])
    b = sample(spec.kinds[1], rng, shapes[1])
    batch = np.broadcast_shapes(*shapes)
    got = results(spec, spec(a, b))
    full_a = np.ascontiguousarray(np.broadcast_to(a, batch + CORE[spec.kinds[0]]))
    full_b = np.ascontiguousarray(np.broadcast_to(b, batch + CORE[spec.kinds[1]]))
    want = results(spec, spec(full_a, full_b))
    for g, w, tr in zip(got, want, trailing(spec)):
        assert g.shape == batch + tr
        assert_same(g, w)


@pytest.mark.parametrize("spec", TWO_ARGS, ids=repr)
def test_broadcasting_incompatible(spec, rng):
    with pytest.raises(ValueError):
        spec(sample(spec.kinds[0], rng, (5,)), sample(spec.kinds[1], rng, (3,)))


# ---------------------------------------------------------------------------
# dtypes
# ---------------------------------------------------------------------------

def exact_args(spec, dtype=None):
    return [np.array(EXACT[k], dtype=dtype) if dtype is not None else EXACT[k]
            for k in spec.kinds]


DTYPE_RULES = [
    (np.float32, np.float32), (np.float64, np.float64), (np.float16, np.float32),
    (np.int8, np.float64), (np.int32, np.float64), (np.int64, np.float64),
    (np.uint16, np.float64), (np.bool_, np.float64), (np.longdouble, np.float64),
    (None, np.float64),   # Python lists and ints
]


@pytest.mark.parametrize("spec", SPECS, ids=repr)
@pytest.mark.parametrize("rule", DTYPE_RULES, ids=lambda r: getattr(r[0], "__name__", "list"))
def test_dtype_rules(spec, rule):
    # design.md: float32 -> float32, float64 -> float64, float16 -> float32;
    # integers, bools, longdouble and lists -> float64.
    in_dtype, out_dtype = rule
    outs = results(spec, spec(*exact_args(spec, in_dtype)))
    calc = np.float32 if out_dtype == np.float32 else np.float64
    want = results(spec, spec(*exact_args(spec, calc)))
    for out, w in zip(outs, want):
        if spec.bool_result:
            assert out.dtype == np.bool_
        else:
            assert out.dtype == out_dtype
        # converting first gives the same numbers (the EXACT inputs are exact
        # in every one of these types)
        np.testing.assert_array_equal(out, w)


@pytest.mark.parametrize("spec", SPECS, ids=repr)
@pytest.mark.parametrize("bad", ["complex", "object", "str"])
def test_bad_dtypes_are_type_errors(spec, bad, rng):
    for pos in range(len(spec.kinds)):
        args = args_for(spec, rng, (2,))
        if bad == "complex":
            args[pos] = args[pos].astype(np.complex128)
        elif bad == "object":
            args[pos] = args[pos].astype(object)
        else:
            args[pos] = args[pos].astype(str)
        with pytest.raises(TypeError):
            spec(*args)


def test_mixed_float32_stays_float32(rng):
    q = sample("q", rng, (3,), np.float32)
    assert eigrot.quat_multiply(q, q).dtype == np.float32
    assert eigrot.quat_rotate(q, sample("v", rng, (3,), np.float32)).dtype == np.float32
    assert eigrot.axis_angle_to_matrix(sample("axis", rng, (3,), np.float32),
                                       np.float32(0.5)).dtype == np.float32


# ---------------------------------------------------------------------------
# memory layouts; inputs never modified
# ---------------------------------------------------------------------------

def _noncontiguous(x):
    # strided along the batch and, where there is one, along the trailing axis
    big = np.zeros((2 * x.shape[0],) + x.shape[1:-1] + (2 * x.shape[-1],), x.dtype) \
        if x.ndim > 1 else np.zeros(2 * x.shape[0], x.dtype)
    if x.ndim > 1:
        big[::2, ..., ::2] = x
        y = big[::2, ..., ::2]
    else:
        big[::2] = x
        y = big[::2]
    assert not y.flags.c_contiguous
    return y


def _negative(x):
    y = x[::-1].copy()[::-1]
    if x.ndim > 1:
        y = y[..., ::-1].copy()[..., ::-1]
    assert any(s < 0 for s in y.strides)
    return y


def _fortran(x):
    y = np.asfortranarray(x)
    if x.ndim > 1:
        assert not y.flags.c_contiguous
    return y


def _readonly(x):
    y = x.copy()
    y.flags.writeable = False
    return y


def _byteswapped(x):
    other = ">" if sys.byteorder == "little" else "<"
    y = x.astype(x.dtype.newbyteorder(other))
    assert not y.dtype.isnative
    return y


LAYOUTS = {"noncontiguous": _noncontiguous, "negative-strides": _negative,
           "fortran": _fortran, "read-only": _readonly, "byteswapped": _byteswapped}


@pytest.mark.parametrize("spec", SPECS, ids=repr)
@pytest.mark.parametrize("layout", LAYOUTS)
def test_any_layout_accepted_never_modified(spec, layout, rng):
    args = args_for(spec, rng, (6,))
    want = results(spec, spec(*args))
    odd = [LAYOUTS[layout](a) for a in args]
    before = [(a.copy(), a.strides, a.flags.writeable) for a in odd]
    got = results(spec, spec(*odd))
    for g, w in zip(got, want):
        assert g.dtype.isnative
        assert g.dtype == w.dtype
        assert_same(g, w)
    for a, (copy, strides, writeable) in zip(odd, before):
        np.testing.assert_array_equal(a, copy)
        assert a.strides == strides and a.flags.writeable == writeable


@pytest.mark.parametrize("spec", SPECS, ids=repr)
def test_inputs_never_modified_float32(spec, rng):
    args = args_for(spec, rng, (4,), np.float32)
    copies = [a.copy() for a in args]
    spec(*args)
    for a, c in zip(args, copies):
        np.testing.assert_array_equal(a, c)


# ---------------------------------------------------------------------------
# out=
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("spec", SINGLE_OUT, ids=repr)
@pytest.mark.parametrize("dtype", [np.float64, np.float32], ids=["float64", "float32"])
def test_out_is_filled_and_returned(spec, dtype, rng):
    args = args_for(spec, rng, (5,), dtype)
    want = spec(*args)
    out = np.full(want.shape, 7, dtype=want.dtype)
    got = spec(*args, out=out)
    assert got is out
    np.testing.assert_array_equal(out, want)


def _bad_outs(want):
    shape, dt = want.shape, want.dtype
    wrong_dt = np.float64 if dt == np.bool_ else (np.float32 if dt == np.float64 else np.float64)
    bad = {
        "missing batch axis": np.empty(shape[1:], dt),
        "extra axis": np.empty((1,) + shape, dt),
        "longer batch": np.empty((shape[0] + 1,) + shape[1:], dt),
        "wrong dtype": np.empty(shape, wrong_dt),
        "non-contiguous": np.empty(shape + (2,), dt)[..., 0],
        "read-only": np.empty(shape, dt),
    }
    bad["read-only"].flags.writeable = False
    if len(shape) > 1:
        bad["fortran"] = np.asfortranarray(np.empty(shape, dt))
        bad["wrong trailing"] = np.empty(shape[:-1] + (shape[-1] + 1,), dt)
    return bad


@pytest.mark.parametrize("spec", SINGLE_OUT, ids=repr)
def test_out_rejects_bad_arrays(spec, rng):
    # design.md: exact shape and dtype, writable, C-contiguous; otherwise ValueError
    args = args_for(spec, rng, (5,))
    want = spec(*args)
    for what, out in _bad_outs(want).items():
        with pytest.raises(ValueError):
            spec(*args, out=out)
            pytest.fail(f"accepted out= with {what}")  # pragma: no cover


@pytest.mark.parametrize("spec", SINGLE_OUT, ids=repr)
def test_out_does_not_touch_inputs(spec, rng):
    args = args_for(spec, rng, (5,))
    copies = [a.copy() for a in args]
    spec(*args, out=np.empty_like(spec(*args)))
    for a, c in zip(args, copies):
        np.testing.assert_array_equal(a, c)


# ---------------------------------------------------------------------------
# wrong trailing shapes: clear, early errors
# ---------------------------------------------------------------------------

BAD_TRAILING = {"q": (5,), "v": (4,), "axis": (2,), "M": (3, 4)}
EXPECTED_PATTERN = {"q": r"\b4\b", "v": r"\b3\b", "axis": r"\b3\b", "M": r"3,\s*3"}


@pytest.mark.parametrize("spec", SPECS, ids=repr)
def test_wrong_trailing_shape_message(spec, rng):
    # design.md: a ValueError that names the function, the argument, the expected
    # shape and the shape it got.
    for pos, kind in enumerate(spec.kinds):
        if kind == "angle":
            continue
        args = args_for(spec, rng, (2,))
        bad_shape = (2,) + BAD_TRAILING[kind]
        args[pos] = np.ones(bad_shape)
        with pytest.raises(ValueError) as err:
            spec(*args)
        msg = str(err.value)
        assert spec.name in msg, msg
        rest = msg.replace(spec.name, "")
        got = r",\s*".join(str(n) for n in bad_shape)
        assert re.search(got, rest), f"got-shape {bad_shape} not in: {msg}"
        assert re.search(EXPECTED_PATTERN[kind], rest), f"expected shape not in: {msg}"
        name = spec.names[pos]
        if name is not None:   # named in design.md
            assert re.search(rf"\b{re.escape(name)}\b", rest), f"argument {name!r} not in: {msg}"


@pytest.mark.parametrize("spec", [s for s in SPECS if s.kinds[0] != "angle"], ids=repr)
def test_scalar_where_array_needed(spec, rng):
    args = args_for(spec, rng, ())
    args[0] = np.float64(1.0)
    with pytest.raises(ValueError):
        spec(*args)


# ---------------------------------------------------------------------------
# zero quaternions and zero axes
# ---------------------------------------------------------------------------

ZERO_AT = [5, 7, 9]   # three bad entries in a batch of 11; the first is at 5


def _assert_count_and_index(msg, count, first):
    assert re.search(rf"\b{count}\b", msg), f"count {count} not in: {msg}"
    assert re.search(rf"\b{first}\b", msg), f"first index {first} not in: {msg}"


@pytest.mark.parametrize("name", NEEDS_ROTATION_Q)
def test_zero_quaternion_is_an_error(name, rng):
    spec = by_name(name)
    args = args_for(spec, rng, (11,))
    args[0][ZERO_AT] = 0.0
    with pytest.raises(ValueError) as err:
        spec(*args)
    _assert_count_and_index(str(err.value), len(ZERO_AT), ZERO_AT[0])
    with pytest.raises(ValueError):
        spec(*([np.zeros(4)] + [a[0] for a in args[1:]]))


def test_zero_quaternion_fine_where_no_rotation_is_needed():
    z = np.zeros(4)
    np.testing.assert_array_equal(eigrot.quat_multiply(z, [1.0, 2, 3, 4]), z)
    np.testing.assert_array_equal(eigrot.quat_conjugate(z), z)
    assert eigrot.quat_norm(z) == 0
    assert eigrot.quat_dot(z, [1.0, 2, 3, 4]) == 0
    np.testing.assert_array_equal(eigrot.wxyz_to_xyzw(z), z)


@pytest.mark.parametrize("name", ["axis_angle_to_matrix", "axis_angle_to_quat"])
def test_zero_axis_with_nonzero_angle_is_an_error(name, rng):
    spec = by_name(name)
    axis, angle = args_for(spec, rng, (11,))
    angle[ZERO_AT] = 0.25
    axis[ZERO_AT] = 0.0
    axis[2] = 0.0     # zero axis, zero angle: allowed
    angle[2] = 0.0
    with pytest.raises(ValueError) as err:
        spec(axis, angle)
    _assert_count_and_index(str(err.value), len(ZERO_AT), ZERO_AT[0])
    # without the bad ones it goes through, and the zero-angle entry is the identity
    ok = np.ones(11, bool)
    ok[ZERO_AT] = False
    res = spec(axis[ok], angle[ok])
    identity = np.eye(3) if name.endswith("matrix") else np.array([1.0, 0, 0, 0])
    np.testing.assert_array_equal(res[2], identity)


# ---------------------------------------------------------------------------
# matrices that are not rotations
# ---------------------------------------------------------------------------

NOT_ROTATIONS = {
    "reflection": np.diag([1.0, -1.0, 1.0]),
    "scaled": 1.5 * np.eye(3),
    "garbage": np.arange(1.0, 10.0).reshape(3, 3),
}


@pytest.mark.parametrize("name", MATRIX_TO)
@pytest.mark.parametrize("bad", NOT_ROTATIONS)
def test_non_rotation_is_an_error_unless_check_false(name, bad, rng):
    spec = by_name(name)
    m = sample("M", rng, (6,))
    good = results(spec, spec(m))
    m[3] = NOT_ROTATIONS[bad]
    with pytest.raises(ValueError):
        spec(m)
    with pytest.raises(ValueError):
        spec(NOT_ROTATIONS[bad])
    res = results(spec, spec(m, check=False))   # no error, the others unchanged
    keep = np.arange(6) != 3
    for r, g in zip(res, good):
        assert r.shape == g.shape
        assert_same(r[keep], g[keep])


@pytest.mark.parametrize("name", MATRIX_TO)
def test_rounding_level_deviations_accepted(name, rng):
    # design.md: rounding-level deviations (say 1e-6 for float64 data read from
    # text) are accepted.
    spec = by_name(name)
    m = sample("M", rng, (50,))
    exact = results(spec, spec(m))
    for noisy in (m + rng.uniform(-1e-6, 1e-6, m.shape), np.round(m, 6)):
        got = results(spec, spec(noisy))
        for g, e in zip(got, exact):
            np.testing.assert_allclose(g, e, rtol=0, atol=1e-5)
    # float32 data is accepted at float32's rounding
    spec(m.astype(np.float32))


# ---------------------------------------------------------------------------
# NaN
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("spec", SPECS, ids=repr)
@pytest.mark.parametrize("how", ["all", "one"])
def test_nan_in_nan_out(spec, how, rng):
    # design.md: NaN in gives NaN out, never a crash or a hang (nor an error).
    for pos in range(len(spec.kinds)):
        args = args_for(spec, rng, (5,))
        clean = results(spec, spec(*args))
        if how == "all" or args[pos].ndim == 1:
            args[pos][2] = np.nan
        else:
            args[pos][2].flat[1] = np.nan
        got = results(spec, spec(*args))
        keep = np.arange(5) != 2
        for g, c in zip(got, clean):
            assert_same(g[keep], c[keep])
        if spec.bool_result:
            assert not got[0][2]
        else:
            assert any(np.isnan(g[2]).any() for g in got), f"no NaN out: {[g[2] for g in got]}"
            if how == "all":
                # every output of a fully NaN rotation has NaN in it (not, e.g.,
                # a finite angle with a NaN axis). Not "all NaN": a NaN angle
                # still leaves the exact 0s and 1 of an elementary matrix, and a
                # NaN axis the cos(angle/2) of a quaternion.
                assert all(np.isnan(g[2]).any() for g in got), [g[2] for g in got]


# ---------------------------------------------------------------------------
# threads
# ---------------------------------------------------------------------------

def test_threads_give_the_same_results(rng):
    q = ref.random_quaternions(rng, 20000)
    m = eigrot.quat_to_matrix(q)
    with ThreadPoolExecutor(4) as pool:
        outs = list(pool.map(lambda _: eigrot.quat_to_matrix(q), range(8)))
        backs = list(pool.map(lambda _: eigrot.matrix_to_quat(m), range(8)))
    for o in outs:
        np.testing.assert_array_equal(o, m)
    for b in backs[1:]:
        np.testing.assert_array_equal(b, backs[0])


# ---------------------------------------------------------------------------
# a clean interpreter exit
# ---------------------------------------------------------------------------

def test_interpreter_exits_cleanly_after_broadcasting():
    # "never a crash": the process must also survive its own shutdown after a
    # call that broadcasts or converts (a C++ function-local static Python object
    # destroyed after finalisation aborts it with "PyThreadState_Get: the
    # function must be called with the GIL held").
    import subprocess

    code = ("import numpy as np, eigrot\n"
            "eigrot.quat_multiply(np.ones((5, 1, 4)), np.ones((3, 4)))\n"
            "eigrot.axis_angle_to_matrix(np.ones((2, 1, 3)), np.ones(4))\n"
            "eigrot.quat_to_matrix(np.ones((3, 4), dtype=np.float16))\n"
            "eigrot.quat_to_matrix(np.ones((4, 3)).T)\n"
            "print('ok')\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert proc.stdout.strip() == "ok"


# ---------------------------------------------------------------------------
# boolean keywords
# ---------------------------------------------------------------------------

_R = ref.random_rotations(np.random.default_rng(5), 2)
#: one valid call per public function that has boolean keywords
FLAG_CALLS = {
    "axis_angle_to_matrix": lambda **kw: eigrot.axis_angle_to_matrix([0, 0, 1], 0.5, **kw),
    "axis_angle_to_quat": lambda **kw: eigrot.axis_angle_to_quat([0, 0, 1], 0.5, **kw),
    "elementary_matrix": lambda **kw: eigrot.elementary_matrix("y", 0.5, **kw),
    "euler_to_matrix": lambda **kw: eigrot.euler_to_matrix([0.1, 0.2, 0.3], "ZYX", **kw),
    "euler_to_quat": lambda **kw: eigrot.euler_to_quat([0.1, 0.2, 0.3], "ZYX", **kw),
    "is_gimbal_lock": lambda **kw: eigrot.is_gimbal_lock(_R, "ZYX", **kw),
    "matrix_to_axis_angle": lambda **kw: eigrot.matrix_to_axis_angle(_R, **kw),
    "matrix_to_euler": lambda **kw: eigrot.matrix_to_euler(_R, "ZYX", **kw),
    "matrix_to_opk": lambda **kw: eigrot.matrix_to_opk(_R, **kw),
    "matrix_to_quat": lambda **kw: eigrot.matrix_to_quat(_R, **kw),
    "matrix_to_rotvec": lambda **kw: eigrot.matrix_to_rotvec(_R, **kw),
    "opk_to_matrix": lambda **kw: eigrot.opk_to_matrix([0.1, 0.2, 0.3], **kw),
    "opk_to_quat": lambda **kw: eigrot.opk_to_quat([0.1, 0.2, 0.3], **kw),
    "quat_to_axis_angle": lambda **kw: eigrot.quat_to_axis_angle([1, 2, 3, 4], **kw),
    "quat_to_euler": lambda **kw: eigrot.quat_to_euler([1, 2, 3, 4], "ZYX", **kw),
    "quat_to_opk": lambda **kw: eigrot.quat_to_opk([1, 2, 3, 4], **kw),
    "quat_to_rotvec": lambda **kw: eigrot.quat_to_rotvec([1, 2, 3, 4], **kw),
    "rotvec_to_matrix": lambda **kw: eigrot.rotvec_to_matrix([0.1, 0.2, 0.3], **kw),
    "rotvec_to_quat": lambda **kw: eigrot.rotvec_to_quat([0.1, 0.2, 0.3], **kw),
    # --- statistics, Davenport angles, Euler series (algebra2)
    "align_vectors": lambda **kw: eigrot.align_vectors([[1, 0, 0], [0, 1, 0]],
                                                       [[0, 1, 0], [1, 0, 0.1]], **kw),
    "davenport_to_matrix": lambda **kw: eigrot.davenport_to_matrix(np.eye(3), [0.1, 0.2, 0.3],
                                                                   **kw),
    "davenport_to_quat": lambda **kw: eigrot.davenport_to_quat(np.eye(3), [0.1, 0.2, 0.3], **kw),
    "matrix_to_davenport": lambda **kw: eigrot.matrix_to_davenport(_R, np.eye(3), **kw),
    "quat_to_davenport": lambda **kw: eigrot.quat_to_davenport([1, 2, 3, 4], np.eye(3), **kw),
    "unwrap_euler": lambda **kw: eigrot.unwrap_euler([[0.1, 0.2, 0.3], [3.1, 0, 0]], "xyz", **kw),
    # algebra (issue 15, algebra1)
    "matrix_angle": lambda **kw: eigrot.matrix_angle(_R, np.eye(3), **kw),
    "matrix_to_mrp": lambda **kw: eigrot.matrix_to_mrp(_R, **kw),
    "matrix_to_gibbs": lambda **kw: eigrot.matrix_to_gibbs(_R, **kw),
}
# derivatives (issue #16)
FLAG_CALLS.update({
    "euler_jacobian": lambda **kw: eigrot.euler_jacobian([0.1, 0.2, 0.3], "ZYX", **kw),
    "opk_jacobian": lambda **kw: eigrot.opk_jacobian([0.1, 0.2, 0.3], **kw),
    "euler_rate_matrix": lambda **kw: eigrot.euler_rate_matrix([0.1, 0.2, 0.3], "ZYX", **kw),
    "euler_rates": lambda **kw: eigrot.euler_rates([0.1, 0.2, 0.3], [0.3, 0, 1], "ZYX", **kw),
})


def _flags_of(name):
    import inspect

    params = inspect.signature(getattr(eigrot, name)).parameters.values()
    return [p.name for p in params if isinstance(p.default, bool)]


def test_every_function_with_a_boolean_keyword_is_covered():
    import inspect

    funcs = [n for n in eigrot.__all__ if inspect.isfunction(getattr(eigrot, n))]
    have = {n for n in funcs if _flags_of(n)}
    assert have == set(FLAG_CALLS)


@pytest.mark.parametrize("name", sorted(FLAG_CALLS))
@pytest.mark.parametrize("bad", [None, 2, -1, 1.0, "no", "", [True], np.int64(1), 2**80],
                         ids=repr)
def test_boolean_keywords_take_only_bools(name, bad):
    # None would read as False (check=None must not switch the rotation test
    # off), "no" as True; 0 and 1 are accepted (..._take_numpy_bools_and_0_1)
    for flag in _flags_of(name):
        msg = f"{name}: argument '{flag}' must be True or False, got {bad!r}"
        with pytest.raises(TypeError, match=re.escape(msg)):
            FLAG_CALLS[name](**{flag: bad})


@pytest.mark.parametrize("name", sorted(FLAG_CALLS))
def test_boolean_keywords_take_numpy_bools_and_0_1(name):
    for flag in _flags_of(name):
        for value in (True, False):
            want = FLAG_CALLS[name](**{flag: value})
            for same in (np.bool_(value), int(value)):
                got = FLAG_CALLS[name](**{flag: same})
                for g, w in zip(*(r if isinstance(r, tuple) else (r,) for r in (got, want))):
                    np.testing.assert_array_equal(g, w)
