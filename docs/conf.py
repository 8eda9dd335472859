"""Sphinx configuration of eigrot's documentation site.

Build (warnings are errors; no network: intersphinx is off):

    pip install ".[docs]" && sphinx-build -W -b html docs docs/_build/html

The figures are drawn at build time from eigrot itself by matplotlib's plot
directive (docs/figures/*.py); no image is checked in.
"""

from __future__ import annotations

import os
import sys

import eigrot

sys.path.insert(0, os.path.abspath("figures"))
sys.path.insert(0, os.path.abspath("_ext"))  # bench_tables: the measured tables from JSON

project = "eigrot"
author = "the eigrot developers"
copyright = "2026, the eigrot developers"
version = release = eigrot.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "matplotlib.sphinxext.plot_directive",
    "myst_parser",
    "bench_tables",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build"]
root_doc = "index"

# API reference: one page per function, from the docstrings.
autosummary_generate = True
autodoc_typehints = "none"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_validation_checks: set[str] = set()

# Figures: drawn when the docs are built, from the scripts in docs/figures.
plot_include_source = False
plot_html_show_source_link = False
plot_html_show_formats = False
plot_formats = [("png", 110)]
plot_rcparams = {"figure.autolayout": True, "font.size": 9}
plot_working_directory = os.path.abspath(os.path.dirname(__file__))

html_theme = "pydata_sphinx_theme"
html_title = f"eigrot {release}"
html_static_path: list[str] = []
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
}
# No network at build time: no intersphinx, no remote images, no analytics.
