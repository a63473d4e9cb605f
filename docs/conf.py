"""Sphinx configuration of the softlube documentation.

Build (from the repository root, with the ``docs`` extra installed)::

    sphinx-build -W --keep-going -b html docs docs/_build/html

``-W`` turns every warning into an error; the tutorial notebooks are executed during the
build (myst-nb) and a failing cell fails the build (``nb_execution_raise_on_error``).
"""

import logging
import os
import sys
from pathlib import Path

import softlube

# The theme's pygments styles (accessible-pygments) call logging.basicConfig(level=INFO) on
# import, which would echo nbclient's INFO lines into the build log; with a root handler in
# place first, that call does nothing. Sphinx's own messages use their own logger.
logging.getLogger().addHandler(logging.NullHandler())

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_ext"))

# The notebooks' kernels read their IPython profile from here (inherited through the
# environment): log level ERROR keeps ipykernel's per-kernel notice about its local TCP
# transport out of the build log; a cell that fails still fails the build.
_IPYTHONDIR = DOCS / "_build" / "ipython"
(_IPYTHONDIR / "profile_default").mkdir(parents=True, exist_ok=True)
(_IPYTHONDIR / "profile_default" / "ipython_kernel_config.py").write_text(
    "c.IPKernelApp.log_level = 'ERROR'\n"
)
os.environ["IPYTHONDIR"] = str(_IPYTHONDIR)

project = "softlube"
author = "The softlube developers"
copyright = "the softlube developers, MIT licence"
release = version = softlube.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_nb",
    "ascii_docstrings",
]

# --- sources ---------------------------------------------------------------------------------
exclude_patterns = ["_build", "_ext", "conf.py", "**.ipynb_checkpoints"]

# the derivation notebooks live in ../notebooks (the tests run them there); a copy is
# rendered under derivations/ (the copies are build products, ignored by git)
for _nb in sorted((DOCS.parent / "notebooks").glob("*.py")):
    _copy = DOCS / "derivations" / _nb.name
    if not _copy.exists() or _copy.read_bytes() != _nb.read_bytes():
        _copy.write_bytes(_nb.read_bytes())
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist", "substitution"]
myst_heading_anchors = 3
suppress_warnings = ["myst.header"]  # design.md and decisions.md start at their own level

# --- notebooks (the tutorials): executed at every build, a failing cell fails it ------------
nb_execution_mode = "force"
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_execution_timeout = 600
nb_execution_in_temp = False  # cells run in the notebook's folder (docs/tutorials)
nb_merge_streams = True
nb_custom_formats = {".py": ["jupytext.reads", {"fmt": "py:percent"}]}
nb_kernel_rgx_aliases = {".*": "python3"}

# --- API reference -----------------------------------------------------------------------------
autodoc_member_order = "bysource"
autodoc_typehints = "none"  # the numpydoc sections carry the types
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
numpydoc_show_class_members = False
numpydoc_validation_checks = set()
numpydoc_xref_param_type = False

# --- output ---------------------------------------------------------------------------------
html_theme = "furo"
html_title = f"softlube {release}"
html_static_path = []
myst_substitutions = {"release": release}
