"""Sphinx configuration of the fivehand documentation (``make docs``).

The site is the Markdown pages of this folder (MyST-Parser) and an API reference generated
from the package's docstrings (Google style, napoleon): ``api.md`` runs ``autosummary``
recursively over :mod:`fivehand`, so the reference follows the package's modules as they are,
with no hand-kept list. Private modules (``_name``) are left out. The build needs no network.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # the checkout's package, also without an editable install

project = "fivehand"
author = "the fivehand authors"
copyright = "the fivehand authors, BSD-3-Clause"
try:
    from fivehand import __version__ as release
except ImportError:  # pragma: no cover - the reference needs the package; the pages do not
    release = ""
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
]

source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store"]
templates_path = ["_templates"]

# --- MyST: the pages are plain GitHub-flavoured Markdown --------------------------------------
myst_enable_extensions = ["dollarmath"]
# "## A heading" gets the anchor GitHub gives it, so page#section links work on both.
myst_heading_anchors = 4


def _site_links(app, docname, source):
    """Links to ``../bench/README.md`` (right when a page is read in the repository) point to
    the site's copy of it, ``benchmarks.md``."""
    source[0] = source[0].replace("](../bench/README.md", "](benchmarks.md")


def setup(app):
    app.connect("source-read", _site_links)


# --- the API reference --------------------------------------------------------------------------
autosummary_generate = True
# Each object is documented once, in the module that defines it (the packages' re-exports
# are the same objects); the module template lists the module's own classes and functions.
autosummary_imported_members = False
# ``python -m fivehand`` runs the command line when imported; the recursive scan imports every
# submodule, so that one is mocked (it is private and not in the reference anyway).
autosummary_mock_imports = ["fivehand.__main__"]
autodoc_default_options = {"show-inheritance": True}
autodoc_member_order = "bysource"
# Type hints go into the parameter descriptions as text. In the signatures they would be
# cross-references to numpy, pinocchio, coal, ... types, which cannot resolve offline
# (intersphinx needs the network and is not used).
autodoc_typehints = "description"
autodoc_typehints_format = "short"
napoleon_google_docstring = True
napoleon_numpy_docstring = False
napoleon_use_rtype = False
napoleon_attr_annotations = True
# "Attributes:" sections become fields of their class, not separate entries: the attributes
# that have their own docstring (NamedTuple and dataclass fields) are documented by autodoc.
napoleon_use_ivar = True

# --- HTML ---------------------------------------------------------------------------------------
html_theme = "furo"
html_title = f"fivehand {release}"
html_static_path: list[str] = []
