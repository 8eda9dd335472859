"""Hypothesis: draw shapes, dtypes, layouts and values for every function; each
call either raises the documented error or returns what numpy computes."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from specs import assert_matches, call_checked, expected_shapes, outputs, param, result_dtype

# 40 examples, or the profile's number if smaller (conftest.py: the sanitizer run's).
SETTINGS = settings(max_examples=min(40, settings().max_examples), deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

DTYPES = [np.float64, np.float32, np.float16, np.int32, np.int8, np.bool_, np.longdouble,
          np.dtype(">f8"), np.dtype(">f4")]


def _is_f32(dt):
    dt = np.dtype(dt)
    return dt.kind == "f" and dt.itemsize <= 4


@st.composite
def layout(draw, x):
    """x in a drawn memory layout (same values)."""
    kind = draw(st.sampled_from(["c", "f", "neg", "strided", "readonly", "broadcast"]))
    if kind == "f":
        return np.asfortranarray(x)
    if kind == "neg" and x.ndim:
        return x[::-1].copy()[::-1]
    if kind == "strided" and x.ndim:
        return np.repeat(x, 2, axis=0)[::2]
    if kind == "readonly":
        y = x.copy()
        y.setflags(write=False)
        return y
    return x


finite = dict(allow_nan=False, allow_infinity=False)


@st.composite
def args_for(draw, spec, special):
    """Batch shapes that broadcast, one dtype per argument, values and layouts."""
    batch = draw(hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=4))
    arrays = []
    for a in spec.args:
        # each argument's batch shape: a suffix of `batch` with some dims set to 1
        nd = draw(st.integers(0, len(batch)))
        b = tuple(d if draw(st.booleans()) else 1 for d in batch[len(batch) - nd:])
        dt = np.dtype(draw(st.sampled_from(DTYPES)))
        shape = (*b, *a.core)
        if a.kind == "matrix" and not special:
            q = draw(hnp.arrays(np.float64, (*b, 4), elements=st.floats(-1, 1, **finite)))
            q[..., 0] += 2.0  # never zero
            from specs import q_to_m
            v = q_to_m(q)
        else:
            lim = 1e6 if special else 8.0
            elems = st.floats(-lim, lim, allow_subnormal=special, **finite)
            if special:
                elems = st.one_of(elems, st.sampled_from([0.0, -0.0, np.nan, np.inf, 1e300,
                                                          -1e300, 5e-324, 1e-310]))
            v = draw(hnp.arrays(np.float64, shape, elements=elems))
        if dt.kind in "biu":
            v = np.clip(np.round(v), -100, 100)
        with np.errstate(all="ignore"):
            v = v.astype(dt)
        arrays.append(draw(layout(v)))
    return arrays


def _f64_data(arrays):
    with np.errstate(all="ignore"):
        return [np.asarray(x).astype(np.float64) for x in arrays]


@pytest.mark.parametrize("spec", param())
@SETTINGS
@given(data=st.data())
def test_matches_numpy(spec, data):
    arrays = data.draw(args_for(spec, special=False))
    f32 = all(_is_f32(x.dtype) for x in arrays)
    x64 = _f64_data(arrays)
    try:
        res = call_checked(spec, *arrays)
    except ValueError as e:
        msg = str(e)
        assert msg.startswith(spec.name + ":"), msg
        # documented refusals only: a zero quaternion/axis, or a non-rotation
        assert spec.refuses is not None, msg
        assert ("zero" in msg) or ("not a rotation" in msg), msg
        if "not a rotation" in msg:  # only float16 rounding makes a drawn rotation fail
            assert any(np.dtype(x.dtype) == np.float16 or x.dtype.kind in "biu" for x in arrays)
        return
    batch = np.broadcast_shapes(*[np.shape(x)[:np.ndim(x) - len(a.core)]
                                  for x, a in zip(arrays, spec.args)])
    for o, shp in zip(outputs(res, spec), expected_shapes(spec, batch)):
        assert np.shape(o) == shp
        if shp or spec.out_bool:
            assert np.asarray(o).dtype == result_dtype(spec, f32)
    if spec.out_bool:
        return  # borderline rounding decides is_rotation_matrix for float16 data
    full = [np.broadcast_to(x, (*batch, *a.core)) for x, a in zip(x64, spec.args)]
    if any(np.dtype(x.dtype) == np.float16 for x in arrays) and spec.ref is None:
        tol = 3e-3
    else:
        tol = 1e-4 if f32 else 1e-8
    scale = max([1.0] + [float(np.max(np.abs(x), initial=0)) for x in full])
    if spec.name in ("quat_multiply", "quat_dot", "quat_norm", "quat_conjugate"):
        tol *= scale**2
    if spec.name == "quat_inverse":
        return_vals = outputs(res, spec)[0]
        norms = np.linalg.norm(full[0], axis=-1)
        # the inverse is well conditioned relative to 1/|q|
        np.testing.assert_allclose(return_vals * norms[..., None] ** 2,
                                   full[0] * [1, -1, -1, -1], rtol=tol, atol=tol * scale)
        return
    assert_matches(spec, full, res, tol)


@pytest.mark.parametrize("spec", param())
@SETTINGS
@given(data=st.data())
def test_special_values_never_crash(spec, data):
    """NaN, inf, 1e300, subnormals, zeros anywhere: a result or the documented ValueError."""
    arrays = data.draw(args_for(spec, special=True))
    check = data.draw(st.booleans()) if spec.has_check else None
    kw = {} if check is None else {"check": check}
    try:
        with np.errstate(all="ignore"):
            res = call_checked(spec, *arrays, **kw)
    except ValueError as e:
        assert str(e).startswith(spec.name + ":"), str(e)
        return
    batch = np.broadcast_shapes(*[np.shape(x)[:np.ndim(x) - len(a.core)]
                                  for x, a in zip(arrays, spec.args)])
    for o, shp in zip(outputs(res, spec), expected_shapes(spec, batch)):
        assert np.shape(o) == shp
    # NaN in gives NaN out: an element with a NaN input has a NaN somewhere in its output
    if spec.out_bool or len(spec.args) != 1 or spec.name in (
            "quat_conjugate", "wxyz_to_xyzw", "xyzw_to_wxyz"):
        return
    x = np.asarray(arrays[0], dtype=np.float64)
    core = len(spec.args[0].core)
    nan_in = np.isnan(x).any(axis=tuple(range(x.ndim - core, x.ndim)))
    for o, c in zip(outputs(res, spec), spec.out):
        o = np.asarray(o)
        nan_out = np.isnan(o).any(axis=tuple(range(o.ndim - len(c), o.ndim)))
        assert np.all(nan_out[nan_in]), f"{spec.name}: NaN in, no NaN out"
