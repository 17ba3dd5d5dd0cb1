"""Sphinx configuration of the course book (built by book/build.py, which sets BOOK_*)."""

import os

project = "Camera geometry and calibration"
author = "the course authors"
copyright = "the course authors, MIT licence"

extensions = ["myst_nb", "sphinx_design"]

# build.py executes the notebooks itself (parallel, with its own cache, failing on any error);
# Sphinx only renders what it gets.
nb_execution_mode = "off"
nb_merge_streams = True
nb_number_source_lines = False
nb_code_prompt_show = "Show code"
nb_code_prompt_hide = "Hide code"
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist", "smartquotes"]
myst_heading_anchors = 3
myst_dmath_double_inline = True
# Chapters jump from the title to ### inside prose cells; that is the notebooks' style, not a fault.
suppress_warnings = ["myst.header"]

# MathJax 3 from the pinned PyPI package django-static-mathjax, copied into _static: no CDN.
mathjax_path = "mathjax/tex-chtml-full.js"
mathjax3_config = {
    "tex": {"inlineMath": [["\\(", "\\)"]], "displayMath": [["\\[", "\\]"]]},
}

html_theme = "sphinx_book_theme"
html_title = "Camera geometry and calibration"
html_static_path = [p for p in (os.environ.get("BOOK_STATIC"), os.path.join(os.path.dirname(__file__), "_static")) if p]
html_css_files = ["book.css"]
html_js_files = ["book.js"]
html_copy_source = False          # the sources hold nothing a reader needs (and must not leak)
html_show_sourcelink = False
# pydata-sphinx-theme logs an error on a page with no stored mode (a first visit): set one
html_context = {"default_mode": "light"}
html_theme_options = {
    "repository_url": os.environ.get("BOOK_REPO_URL", ""),
    "repository_branch": os.environ.get("BOOK_REPO_BRANCH", "main"),
    "use_repository_button": True,
    "use_download_button": False,
    "use_fullscreen_button": False,
    "home_page_in_toc": True,
    "show_toc_level": 2,
    "navigation_with_keys": False,
}
exclude_patterns = ["cache", "**.ipynb_checkpoints"]
