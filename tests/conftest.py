"""Shared fixtures for the eigrot test suite.

The test modules import the reference implementation as ``import reference``;
this directory is put on ``sys.path`` here so that this works under any pytest
import mode (``--import-mode=importlib`` does not add it). Nothing in this file
imports eigrot, so ``tests/test_reference.py`` runs without the extension.
"""

from __future__ import annotations

import os
import sys

import numpy as np
import pytest

_HERE = os.path.dirname(os.path.abspath(__file__))
if _HERE not in sys.path:
    sys.path.insert(0, _HERE)

import reference as ref  # noqa: E402

try:  # hypothesis: modest and deterministic, so the suite stays fast
    from hypothesis import HealthCheck, settings

    settings.register_profile(
        "eigrot",
        max_examples=60,
        deadline=None,
        derandomize=True,
        suppress_health_check=[HealthCheck.too_slow],
    )
    # EIGROT_HYPOTHESIS_PROFILE=sanitize (.ci/sanitize.sh): the same tests on fewer
    # examples, each call at -O0 under ASan/UBSan being tens of times slower (the
    # optimised suite runs the full number).
    settings.register_profile("sanitize", parent=settings.get_profile("eigrot"),
                              max_examples=10)
    settings.load_profile(os.environ.get("EIGROT_HYPOTHESIS_PROFILE", "eigrot"))
except ImportError:  # pragma: no cover - hypothesis is a test dependency
    pass

SEED = 20240613

#: Tolerance per dtype for the accuracy tests: 1e-15 for float64 (design target,
#: ~4.5 ulps of 1.0) and 1e-6 for float32 (~8 ulps of 1.0 in float32).
TOLERANCE = {np.float64: 1e-15, np.float32: 1e-6}


@pytest.fixture
def rng():
    """A freshly seeded generator: every test sees the same numbers."""
    return np.random.default_rng(SEED)


@pytest.fixture(params=[np.float64, np.float32], ids=["float64", "float32"])
def dtype(request):
    """Both floating types the kernels are compiled for."""
    return request.param


@pytest.fixture
def tol(dtype):
    return TOLERANCE[dtype]


@pytest.fixture
def quats(rng):
    """200 uniformly distributed unit quaternions (not canonicalised), float64."""
    return ref.random_quaternions(rng, 200)


@pytest.fixture
def rotations(quats):
    """The reference matrices of ``quats``, shape (200, 3, 3), float64."""
    return np.array([ref.quat_to_matrix(q) for q in quats])


@pytest.fixture
def hard_cases(rng):
    """(label, axis, angle) for identity, 1e-12, 1e-8, pi - 1e-8 and pi about
    each coordinate axis and three random axes."""
    return ref.hard_axis_angles(rng, n_random_axes=3)
