# Jupyter Book 1 configuration for twoport-haptics
title: "Two-port haptics: an executable companion to Adams & Hannaford (1998)"
author: "The twoport-haptics project"
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns:
  - ".venv/**"
  - "_build/**"
  - "pkg/**"
  - "tests/**"
  - "benchmarks/**"
  - "figures/**"
  - "README.md"
  - ".ci/**"
  - "**.ipynb_checkpoints"

execute:
  execute_notebooks: cache
  timeout: 120
  allow_errors: false
  stderr_output: error

bibtex_bibfiles:
  - book/references.bib

parse:
  myst_enable_extensions:
    - amsmath
    - dollarmath
    - colon_fence
    - deflist
    - substitution

sphinx:
  # Changed notebooks are executed in parallel before Sphinx reads them (book/_ext).
  local_extensions:
    parallel_execution: book/_ext
    # the API page's re-exported constants (book/api.md)
    api_data: book/_ext
    # every tp.NAME written as inline code links to its API entry
    api_links: book/_ext
    # no console error: each <script> once (sphinx-thebe's is added twice), a theme mode
    quiet_console: book/_ext
    # launch buttons and install cells only when repository: url: below is set
    launch: book/_ext
  extra_extensions:
    - sphinx_exercise
    # the API reference (book/api.md) from the docstrings, numpy style
    - sphinx.ext.autodoc
    - sphinx.ext.autosummary
    - sphinx.ext.napoleon
    # MathJax 3 served from the book itself (copied to _build/html/_static/mathjax),
    # so that pages typeset their equations with no network.
    - sphinx-mathjax-offline
  config:
    numfig: true
    math_numfig: true
    math_eqref_format: "Eq. ({number})"
    numfig_secnum_depth: 1
    bibtex_reference_style: author_year
    bibtex_default_style: plain
    nb_execution_show_tb: true
    # Markdown outputs (glued tables) are parsed as MyST, so that their tables are tables.
    nb_render_markdown_format: myst
    # One output block per cell and stream: a loop that prints row by row is one table.
    nb_merge_streams: true
    nb_execution_raise_on_error: true
    suppress_warnings: []
    html_show_copyright: false
    # API reference (book/api.md): numpy-style docstrings; the type lines state ranges
    # ("T : float in [1e-20, 1e20]"), which are not class names, so unresolved py-domain
    # references are not warnings (every documented name still gets its anchor).
    napoleon_google_docstring: false
    napoleon_numpy_docstring: true
    napoleon_use_ivar: true
    autodoc_member_order: bysource
    autodoc_typehints: none
    nitpick_ignore_regex: [["py:.*", ".*"]]
    # Markdown links [text](target) resolve to pages and labels only: with the API page,
    # a target such as `toy` would also match the module twoport.toy.
    myst_ref_domains: ["std", "citation"]
    html_static_path: ["book/_static"]
    html_css_files: ["custom.css"]
    # One search: the header's search button (Ctrl+K).  The theme also puts a
    # search field at the top of the sidebar; two boxes for one index.
    html_sidebars:
      "**": ["navbar-logo.html", "icon-links.html", "sbt-sidebar-nav.html"]

# Where the book lives online: the one place to set it.  While `url` is empty (the
# repository is not published yet) the built book shows no launch buttons (Binder, Colab)
# and no install cell (book/_ext/launch.py); set it to the published address, e.g.
# https://github.com/OWNER/twoport-haptics, and both appear, pointing there.
repository:
  url: ""
  path_to_book: ""
  branch: main

html:
  # a page's own icon: without one the browser asks for /favicon.ico, a 404 on every visit
  favicon: book/_static/favicon.svg
  use_issues_button: false
  use_repository_button: false
  home_page_in_navbar: true

launch_buttons:
  notebook_interface: classic
  binderhub_url: https://mybinder.org
  colab_url: https://colab.research.google.com
  thebe: false
