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
