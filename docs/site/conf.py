# Sphinx configuration of the documentation site (built by docs/site/build.sh, which lays out the source
# folder this file is read for: the README as the front page, docs/*.md, the API page).
project = "ashev"
author = "the ashev authors"
extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.napoleon"]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
# Headings up to level 4 get anchors that links may name (`GUIDE.md#python`); a link to a missing page or
# anchor is a warning, and the build runs with warnings as errors.
myst_heading_anchors = 4
myst_enable_extensions = ["dollarmath"]
# The API reference: the installed module's docstrings (Google style), members in source order.
autodoc_default_options = {"members": True, "undoc-members": True, "member-order": "bysource"}
autodoc_typehints = "none"
napoleon_google_docstring = True
napoleon_numpy_docstring = False
html_theme = "alabaster"
html_theme_options = {"nosidebar": False}
html_show_sourcelink = False
html_copy_source = False


def _no_inline_type(app, what, name, obj, options, lines):
    """The module's property docstrings start with a sentence, not `type: description` (napoleon would
    take the text before a first colon for the type): an empty first line tells napoleon there is none."""
    if what in ("attribute", "property") and lines and lines[0].strip():
        lines.insert(0, "")


def setup(app):
    app.connect("autodoc-process-docstring", _no_inline_type, priority=100)
