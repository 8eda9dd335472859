"""The shared batching layer: broadcasting copies, one-rotation fast path, out=."""

import subprocess
import sys

import eigrot
import numpy as np


def test_broadcast_copy_then_clean_exit():
    # Broadcasting two batch shapes against each other used to leave Python
    # objects in C++ statics that were destroyed after interpreter shutdown
    # (abort, exit code 134).
    code = (
        "import numpy as np, eigrot\n"
        "r = eigrot.quat_multiply(np.ones((3, 1, 4)), np.ones((2, 4)))\n"
        "assert r.shape == (3, 2, 4)\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


def test_broadcast_copy_values():
    rng = np.random.default_rng(0)
    p = rng.normal(size=(3, 1, 4)).astype(">f8")  # byte-swapped: converted while copied
    q = rng.normal(size=(2, 4))
    r = eigrot.quat_multiply(p, q)
    for i in range(3):
        for j in range(2):
            np.testing.assert_array_equal(r[i, j], eigrot.quat_multiply(p[i, 0], q[j]))


def test_single_rotation_results_are_fresh_arrays():
    q = np.array([1.0, 0.0, 0.0, 0.0])
    a = eigrot.quat_to_matrix(q)
    b = eigrot.quat_to_matrix(q)
    assert a is not b and a.shape == (3, 3) and a.flags.c_contiguous and a.flags.writeable
    assert type(eigrot.quat_norm(q)) is np.float64  # a numpy scalar for one rotation


def test_out_is_returned_and_in_place_is_safe():
    rng = np.random.default_rng(1)
    q = rng.normal(size=(1000, 4))
    expect = eigrot.quat_multiply(q, q)
    out = q.copy()
    assert eigrot.quat_multiply(out, out, out=out) is out
    np.testing.assert_array_equal(out, expect)


# --- Python numbers held without a 0-d array, scalar results without one (N = 1 path)

def test_python_float_argument_same_as_array_argument():
    rng = np.random.default_rng(3)
    for dt in (np.float64, np.float32):
        p, q = rng.normal(size=(2, 4)).astype(dt)
        for t in (0.3, -1.7, 2.0, float("nan"), float("inf")):
            a = eigrot.quat_slerp(p, q, t)  # a Python float: weak precision (NEP 50)
            b = eigrot.quat_slerp(p, q, np.asarray(t, dt))
            assert a.dtype == dt
            np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(eigrot.quat_power(q, 0.37),
                                      eigrot.quat_power(q, np.asarray(0.37, dt)))
        # a batch with a Python float broadcast against it
        qs = rng.normal(size=(5, 4)).astype(dt)
        np.testing.assert_array_equal(eigrot.quat_power(qs, 0.5),
                                      eigrot.quat_power(qs, np.full(5, 0.5, dt)))


def test_python_int_argument_same_as_array_argument():
    q = np.array([0.6, 0.8, 0.0, 0.0])
    np.testing.assert_array_equal(eigrot.quat_power(q, 3), eigrot.quat_power(q, 3.0))
    np.testing.assert_allclose(eigrot.quat_power(q, 2), eigrot.quat_multiply(q, q), atol=1e-15)
    q32 = q.astype(np.float32)
    for t in (2, -5, 2**53, -(2**53), 2**60, -(2**62)):  # the last two: through np.asarray (int64)
        a = eigrot.quat_power(q32, t)
        assert a.dtype == np.float32
        np.testing.assert_array_equal(a, eigrot.quat_power(q32, np.asarray(float(t), np.float32)))
    assert eigrot.euler_to_matrix(1, "z").dtype == np.float64
    np.testing.assert_array_equal(eigrot.euler_to_matrix(1, "z"),
                                  eigrot.euler_to_matrix([1.0], "z"))


def test_python_float_overflowing_float32_warns_as_numpy_cast():
    import warnings

    q32 = np.array([1.0, 0.0, 0.0, 0.0], np.float32)
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        r = eigrot.quat_power(q32, 1e300)
    assert r.dtype == np.float32
    assert any(issubclass(x.category, RuntimeWarning) and "overflow" in str(x.message) for x in w)


def test_python_bool_and_float_subclass_take_the_array_path():
    q = np.array([0.6, 0.8, 0.0, 0.0], np.float32)
    # np.float64 is a float subclass; True an int subclass: np.asarray decides as before
    assert eigrot.quat_power(q, np.float64(0.5)).dtype == np.float32  # (a numpy scalar is weak too)
    np.testing.assert_array_equal(eigrot.quat_power(q, True), eigrot.quat_power(q, 1.0))


def test_scalar_results_are_numpy_scalars_of_the_precision():
    p = np.array([1.0, 0.0, 0.0, 0.0])
    q = np.array([0.6, 0.8, 0.0, 0.0])
    a = eigrot.quat_angle(p, q)
    assert type(a) is np.float64 and a == eigrot.quat_angle(p[None], q[None])[0]
    a32 = eigrot.quat_angle(p.astype(np.float32), q.astype(np.float32))
    assert type(a32) is np.float32
    assert a32 == eigrot.quat_angle(p[None].astype(np.float32), q[None].astype(np.float32))[0]
    A = eigrot.quat_to_matrix(q)
    assert type(eigrot.matrix_angle(A, A.T)) is np.float64
    # errors of one rotation with a scalar result: as for a batch
    import pytest

    with pytest.raises(ValueError, match=r"quat_angle: zero-norm quaternion in argument 'q'.*"
                                         r"\(1 of 1, first at index \(\)\)"):
        eigrot.quat_angle(p, np.zeros(4))
    out = np.empty(())
    assert eigrot.quat_angle(p, q, out=out) is out and out[()] == a
