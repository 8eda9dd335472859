"""Awkward values: NaN, inf, huge and tiny numbers, zero quaternions and axes,
matrices that are not rotations, and matrices that are rotations up to rounding."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import warnings

import eigrot
import numpy as np
import pytest
from specs import (
    assert_matches,
    call_checked,
    inputs,
    outputs,
    param,
    q_to_m,
    random_rotations,
)


@pytest.fixture
def rng():
    return np.random.default_rng(7)


def _elem(o, idx):
    return np.asarray(o)[idx]


# ---------------------------------------------------------------------------
# NaN in, NaN out; inf never crashes; neighbours unaffected.


@pytest.mark.parametrize("spec", param())
@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf], ids=["nan", "inf", "-inf"])
def test_non_finite(spec, value, rng):
    for i in range(len(spec.args)):
        x = inputs(spec, (3,), rng)
        clean = spec.call(*x)
        bad = [v.copy() for v in x]
        bad[i][1, ...] = value if spec.args[i].core == () else bad[i][1]
        if spec.args[i].core:
            bad[i][1].flat[0] = value
        try:
            res = call_checked(spec, *bad)
        except ValueError:
            assert not np.isnan(value), "NaN in must give NaN out, not an error"
            continue  # inf: refusing is a documented answer (e.g. "not a rotation")
        for o, c in zip(outputs(res, spec), outputs(clean, spec)):
            o = np.asarray(o)
            np.testing.assert_array_equal(o[[0, 2]], np.asarray(c)[[0, 2]])
            if np.isnan(value):
                if o.dtype == bool:
                    assert not o[1].any()
                else:
                    assert np.isnan(o[1]).any(), f"{spec.name}: NaN in gave {o[1]}"


def test_nan_angle_with_zero_axis_is_nan():
    for f in (eigrot.axis_angle_to_matrix, eigrot.axis_angle_to_quat):
        assert np.isnan(f([0.0, 0, 0], np.nan)).all()


# ---------------------------------------------------------------------------
# Huge and tiny magnitudes


SCALES64 = [1e300, 1e-300, 1e-310]  # 1e-310: subnormal, still ~45 bits
SCALES32 = [1e30, 1e-30, 1e-40]


@pytest.mark.parametrize("spec", param(pred=lambda s: s.scale_invariant))
@pytest.mark.parametrize("dt", [np.float64, np.float32], ids=["f64", "f32"])
def test_scale_invariant_at_extreme_magnitudes(spec, dt, rng):
    """Rotations of s*q (and of axes s*u) do not depend on s > 0, 1e300 and
    subnormals included; before the fix |q|^2 overflowed (identity) or
    underflowed (called a zero quaternion)."""
    x = [v.astype(dt) for v in inputs(spec, (8,), rng)]
    ref = spec.call(*x)
    for s in SCALES64 if dt == np.float64 else SCALES32:
        y = [(v * dt(s)).astype(dt) if a.kind in ("quat", "axis") else v
             for v, a in zip(x, spec.args)]
        res = call_checked(spec, *y)
        tol = 1e-9 if dt == np.float64 else 2e-5
        if s < (1e-305 if dt == np.float64 else 1e-38):
            tol = 1e-6 if dt == np.float64 else 5e-3  # subnormals carry fewer digits
        for o, r in zip(outputs(res, spec), outputs(ref, spec)):
            assert np.all(np.isfinite(o)), f"{spec.name} at scale {s}: {o}"
            if spec.quat_out:
                d = np.minimum(abs(o - r).max(-1), abs(o + r).max(-1))
                assert d.max() <= tol
            else:
                np.testing.assert_allclose(o, r, rtol=tol, atol=tol, err_msg=f"scale {s}")


@pytest.mark.parametrize("s", [1e300, 1e-300, 1e-310, 1e150, 1e-160])
def test_quat_norm_and_inverse_extreme(s, rng):
    q = rng.normal(size=(6, 4))
    n = np.linalg.norm(q, axis=-1)
    np.testing.assert_allclose(eigrot.quat_norm(q * s), n * s, rtol=1e-6 if s < 1e-305 else 1e-14)
    if s >= 1e-300:
        inv = q * [1, -1, -1, -1] / (n**2)[:, None]
        np.testing.assert_allclose(eigrot.quat_inverse(q * s), inv / s, rtol=1e-13)


def test_quat_rotate_huge_quaternion_rotates():
    """[1e300, 1e300, 0, 0] is 90 degrees about x (before: the identity)."""
    q = np.array([1e300, 1e300, 0, 0])
    np.testing.assert_allclose(eigrot.quat_rotate(q, [0.0, 1, 0]), [0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(eigrot.quat_to_matrix(q), eigrot.elementary_matrix("x", np.pi / 2),
                               atol=1e-15)
    axis, angle = eigrot.quat_to_axis_angle(q)
    np.testing.assert_allclose(axis, [1, 0, 0])
    assert abs(angle - np.pi / 2) < 1e-15


@pytest.mark.parametrize("spec", param())
@pytest.mark.parametrize("big", [1e300, 1e-300, 5e-324], ids=["1e300", "1e-300", "subnormal"])
def test_extreme_values_never_crash(spec, big, rng):
    """Every argument at an extreme magnitude: a result or a documented error."""
    for i in range(len(spec.args)):
        x = inputs(spec, (4,), rng)
        x[i] = x[i] * big
        try:
            res = call_checked(spec, *x)
        except ValueError as e:
            assert str(e).startswith(spec.name + ":")
            continue
        for o in outputs(res, spec):
            assert np.shape(o)[:1] == (4,)


@pytest.mark.parametrize("spec", param(pred=lambda s: any(a.kind in ("angle", "angles", "rotvec")
                                                          for a in s.args)))
def test_huge_angles_give_rotations(spec, rng):
    x = inputs(spec, (5,), rng)
    for i, a in enumerate(spec.args):
        if a.kind in ("angle", "angles", "rotvec"):
            x[i] = x[i] * 1e300 if a.kind != "rotvec" else x[i] * 1e299
    res = call_checked(spec, *x)
    for o in outputs(res, spec):
        assert np.all(np.isfinite(o))
    if spec.out[0] == (3, 3):
        assert eigrot.is_rotation_matrix(res, atol=1e-9).all()


# ---------------------------------------------------------------------------
# Zero quaternions and zero axes


@pytest.mark.parametrize("spec", param(pred=lambda s: s.refuses == "zero_quat"))
@pytest.mark.parametrize("zero", [0.0, -0.0], ids=["+0", "-0"])
def test_zero_quaternion_refused(spec, zero, rng):
    x = inputs(spec, (2, 3), rng)
    i = [a.kind for a in spec.args].index("quat")
    x[i][0, 2] = zero
    x[i][1, 1] = zero
    with pytest.raises(ValueError) as e:
        call_checked(spec, *x)
    msg = str(e.value)
    assert msg.startswith(spec.name + ":"), msg
    assert "zero" in msg and f"'{spec.args[i].name}'" in msg, msg
    assert "2 of 6" in msg and "first at index (0, 2)" in msg, msg


@pytest.mark.parametrize("spec", param(pred=lambda s: s.refuses == "zero_quat"))
def test_single_zero_quaternion(spec, rng):
    x = inputs(spec, (), rng)
    i = [a.kind for a in spec.args].index("quat")
    x[i] = np.zeros(4)
    with pytest.raises(ValueError, match=r"1 of 1, first at index \(\)"):
        call_checked(spec, *x)


@pytest.mark.parametrize("spec", param(pred=lambda s: s.refuses is None and
                                       any(a.kind == "quat" for a in s.args)))
def test_zero_quaternion_where_no_rotation_is_needed(spec, rng):
    x = inputs(spec, (3,), rng)
    for i, a in enumerate(spec.args):
        if a.kind == "quat":
            x[i][1] = 0
    assert_matches(spec, x, call_checked(spec, *x), 1e-12)


@pytest.mark.parametrize("spec", param(pred=lambda s: s.refuses == "zero_axis"))
def test_zero_axis(spec, rng):
    axis = rng.normal(size=(4, 3))
    angle = rng.uniform(0.1, 3, size=4)
    axis[1] = 0
    axis[3] = -0.0
    with pytest.raises(ValueError) as e:
        call_checked(spec, axis, angle)
    msg = str(e.value)
    assert msg.startswith(spec.name + ":") and "zero axis" in msg and "'axis'" in msg, msg
    assert "2 of 4" in msg and "first at index (1,)" in msg, msg
    # a zero axis with a zero angle is the identity
    angle[[1, 3]] = [0.0, -0.0]
    res = call_checked(spec, axis, angle)
    ident = np.eye(3) if spec.out[0] == (3, 3) else np.array([1.0, 0, 0, 0])
    np.testing.assert_array_equal(res[1], ident)
    np.testing.assert_array_equal(res[3], ident)


# ---------------------------------------------------------------------------
# Matrices that are not rotations, and rotations up to rounding


def _not_rotations(rng):
    R = random_rotations(rng, ())
    return {
        "reflection": np.diag([1.0, 1.0, -1.0]),
        "reflected-rotation": -R,
        "scaled-1.01": 1.01 * R,
        "scaled-2": 2 * R,
        "zeros": np.zeros((3, 3)),
        "ones": np.ones((3, 3)),
        "random": rng.normal(size=(3, 3)),
        "shear": np.eye(3) + np.triu(np.ones((3, 3)), 1) * 0.1,
        "off-by-1e-3": R + 1e-3 * rng.normal(size=(3, 3)),
        "huge": 1e300 * R,
    }


NOT_ROTATIONS = list(_not_rotations(np.random.default_rng(0)))


@pytest.mark.parametrize("spec", param(pred=lambda s: s.refuses == "not_rotation"))
@pytest.mark.parametrize("which", NOT_ROTATIONS)
def test_not_a_rotation(spec, which, rng):
    M = random_rotations(rng, (2, 2))
    M[1, 0] = _not_rotations(rng)[which]
    rest = inputs(spec, (2, 2), rng)[1:]  # further arguments (matrix_angle's B): rotations
    with pytest.raises(ValueError) as e:
        call_checked(spec, M, *rest)
    msg = str(e.value)
    assert msg.startswith(spec.name + ":"), msg
    name = spec.args[0].name  # 'M' (photogrammetry's camera matrices: 'R')
    assert f"'{name}'" in msg and "not a rotation matrix" in msg and "check=False" in msg, msg
    assert "1 of 4" in msg and "first at index (1, 0)" in msg, msg
    # check=False converts it anyway, without crashing; the rotations are unaffected
    res = call_checked(spec, M, *rest, check=False)
    good = call_checked(spec, M[0], *[r[0] for r in rest])
    for o, g in zip(outputs(res, spec), outputs(good, spec)):
        np.testing.assert_array_equal(np.asarray(o)[0], g)


@pytest.mark.parametrize("spec", param(pred=lambda s: s.refuses == "not_rotation"))
@pytest.mark.parametrize("noise", ["1e-6", "1e-5", "6-digits", "float32"])
def test_rounding_level_accepted(spec, noise, rng):
    R = random_rotations(rng, (20,))
    if noise == "6-digits":
        M = np.array([[[float(f"{v:.6g}") for v in row] for row in m] for m in R])
    elif noise == "float32":
        M = R.astype(np.float32)
    else:
        M = R + float(noise) * rng.uniform(-1, 1, size=R.shape)
    rest = inputs(spec, (20,), rng)[1:]  # further arguments (matrix_angle's B)
    res = call_checked(spec, M, *rest)
    assert_matches(spec, [R, *rest], res, 1e-4)


def test_is_rotation_matrix_not_rotations(rng):
    for name, M in _not_rotations(rng).items():
        assert not eigrot.is_rotation_matrix(M), name
    assert not eigrot.is_rotation_matrix(np.full((3, 3), np.nan))
    R = random_rotations(rng, (10,))
    assert eigrot.is_rotation_matrix(R).all()
    assert eigrot.is_rotation_matrix(R + 1e-7).all()
    assert not eigrot.is_rotation_matrix(R + 1e-5).any()


def test_orthonormalize_awkward(rng):
    R = random_rotations(rng, (4,))
    for s in (1e300, 1e-300, 1.0):
        np.testing.assert_allclose(eigrot.orthonormalize(R * s), R, atol=1e-12)
    for M in _not_rotations(rng).values():
        assert eigrot.is_rotation_matrix(eigrot.orthonormalize(M), atol=1e-9)
    assert np.isnan(eigrot.orthonormalize(np.full((3, 3), np.inf))).all()
    assert np.isnan(eigrot.orthonormalize(np.full((3, 3), np.nan))).all()


def test_quat_to_matrix_subnormal_quaternion():
    q = np.array([0.0, 5e-324, 0, 0])  # 180 degrees about x
    np.testing.assert_array_equal(eigrot.quat_to_matrix(q), np.diag([1.0, -1, -1]))
    np.testing.assert_array_equal(eigrot.quat_normalize(q), [0, 1.0, 0, 0])
    np.testing.assert_allclose(q_to_m(q / 5e-324), eigrot.quat_to_matrix(q))


# ---------------------------------------------------------------------------
# Process-level: exit after broadcasting; batches too large to index.


def test_clean_exit_after_broadcasting():
    """A non-trivial broadcast used to leave a static py::object whose
    destructor ran after interpreter finalisation: "Fatal Python error:
    PyThreadState_Get" and SIGABRT at exit."""
    code = textwrap.dedent("""
        import numpy as np, eigrot
        r = eigrot.quat_dot(np.ones((3, 1, 4)), np.ones((1, 2, 4)))
        assert r.shape == (3, 2)
        print("ok")
    """)
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "ok" and "Fatal" not in p.stderr


def test_batch_too_large_to_index():
    """(2**40, 1) x (1, 2**40) broadcast: the element count overflows an index;
    before the fix it was computed with signed overflow (undefined behaviour)."""
    a = np.broadcast_to(np.ones(4), (2**40, 1, 4))
    b = np.broadcast_to(np.ones(4), (1, 2**40, 4))
    with pytest.raises(ValueError, match=r"quat_dot: the batch shape .* is too large"):
        eigrot.quat_dot(a, b)
    with pytest.raises((ValueError, MemoryError)):
        eigrot.quat_multiply(np.broadcast_to(np.ones(4), (2**62, 4)), np.ones(4))


# ---------------------------------------------------------------------------
# In place, the rare elements that a blocked kernel redoes one by one
# (quaternions and axes so large or small that they are rescaled, zeros)
# are computed from their own input, not from the output just written over it.


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("spec", param(pred=lambda s: s.takes_out and not s.out_bool and any(
    a.core == s.out[0] for a in s.args)))
def test_in_place_with_redone_elements(spec, dtype, rng):
    same = [i for i, a in enumerate(spec.args) if a.core == spec.out[0]]
    big, small = (1e300, 1e-300) if dtype == np.float64 else (1e30, 1e-30)
    x = inputs(spec, (40,), rng)
    for a, v in zip(spec.args, x):
        if a.kind in ("quat", "axis"):
            v[3] *= big
            v[17] *= small
            v[20:36:5] *= big  # several in one block of 16
    x = [v.astype(dtype) for v in x]
    want = spec.call(*[v.copy() for v in x])
    for i in same:
        y = [v.copy() for v in x]
        got = spec.call(*y, out=y[i])
        np.testing.assert_array_equal(
            got, want, err_msg=f"{spec.name} in place on '{spec.args[i].name}'")


# ---------------------------------------------------------------------------
# Every output element is written, whatever the input (a kernel that skips an
# element would leave whatever the memory held: here a sentinel).


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("spec", param(pred=lambda s: s.takes_out and not s.out_bool))
def test_every_output_element_written(spec, dtype, rng):
    n = 70
    big = 1e300 if dtype == np.float64 else 1e30
    x = inputs(spec, (n,), rng)
    specials = [np.nan, np.inf, -np.inf, big, -big, 1 / big, 0.0]
    for v in x:
        for j in range(0, n, 3):
            v[j].flat[j % v[j].size] = specials[(j // 3) % len(specials)]
    x = [v.astype(dtype) for v in x]
    kws = [{"check": False}, {}] if spec.has_check else [{}]
    for kw in kws:
        out = np.full((n, *spec.out[0]), 12345.0, dtype)
        try:
            with np.errstate(all="ignore"), warnings.catch_warnings():
                warnings.simplefilter("ignore")
                spec.call(*x, out=out, **kw)
        except ValueError:
            continue  # refused (zero quaternion, not a rotation): a documented answer
        assert not (out == 12345.0).any(), f"{spec.name}{kw}: elements left unwritten"


# ---------------------------------------------------------------------------
# The batch kernels' rotation test (a fast vectorised bound, then the exact
# test where the bound is unsure) refuses exactly the matrices whose deviation
# from a rotation exceeds 1e-4, also for matrices near that limit.


@pytest.mark.parametrize("spec", param(pred=lambda s: s.has_check))
def test_rotation_check_near_the_tolerance(spec, rng):
    import re

    from specs import rotation_deviation

    n = 4000
    R = random_rotations(rng, (n,))
    E = rng.normal(size=(n, 3, 3))
    E /= np.abs(E).max(axis=(1, 2), keepdims=True)
    M = R + E * 10 ** rng.uniform(-6.5, -3, size=(n, 1, 1))  # deviations ~1e-6 .. 1e-3
    dev = rotation_deviation(M)
    keep = np.abs(dev / 1e-4 - 1) > 1e-6  # leave out rounding ties at the limit
    M, dev = M[keep], dev[keep]
    bad = np.flatnonzero(dev > 1e-4)
    assert 0 < bad.size < M.shape[0]
    rest = [eigrot.quat_to_matrix([1.0, 0, 0, 0])] * (len(spec.args) - 1)  # (matrix_angle's B)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(ValueError) as e:
            spec.call(M, *rest)
        spec.call(np.delete(M, bad, axis=0), *rest)  # all the others are accepted
    m = re.search(r"\((\d+) of (\d+), first at index \((\d+),\)\)", str(e.value))
    assert m, str(e.value)
    assert (int(m.group(1)), int(m.group(2)), int(m.group(3))) == (bad.size, M.shape[0], bad[0])
