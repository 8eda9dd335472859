"""The version is set in one place, cpp/include/eigrot/version.hpp."""

import importlib.metadata
import pathlib
import re

import eigrot

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_version_comes_from_version_hpp():
    text = (ROOT / "cpp" / "include" / "eigrot" / "version.hpp").read_text()
    s = re.search(r'#define EIGROT_VERSION_STRING "([^"]+)"', text).group(1)
    parts = [re.search(rf"#define EIGROT_VERSION_{k} (\d+)", text).group(1)
             for k in ("MAJOR", "MINOR", "PATCH")]
    assert s == ".".join(parts)
    assert eigrot.__version__ == s
    assert importlib.metadata.version("eigrot") == s
    # nowhere else: pyproject reads it, CMake reads it
    assert 'dynamic = ["version"]' in (ROOT / "pyproject.toml").read_text()
    assert "project(eigrot VERSION ${_eigrot_version}" in (ROOT / "CMakeLists.txt").read_text()
    changelog = (ROOT / "CHANGELOG.md").read_text()
    assert "## [Unreleased]" in changelog and "## [0.1.0]" in changelog
