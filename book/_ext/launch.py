"""Launch buttons and install cells only when the book's repository address is published.

The address is written once, as ``repository: url:`` in ``_config.yml`` (Jupyter Book passes
it to the theme as ``html_theme_options["repository_url"]``).  While it is empty (the
repository is not published yet), a reader on Binder or Colab would meet a dead link, so the
built book shows neither:

* the theme's launch buttons (Binder, Colab, JupyterHub, ...) are switched off, by clearing
  their providers in ``html_theme_options["launch_buttons"]`` (the theme adds no button
  without a provider);
* the notebooks' install cells are removed from the built pages: a code cell tagged
  ``install``, or one that runs ``%pip install`` (an install cell by what it does).

With an address set, the launch buttons point at it and the install cells are shown as the
notebooks have them.  ``tests/test_built_book.py`` checks the built book against the address
it was built with, and ``tests/test_launch.py`` builds a small book both ways.
"""

import re

from docutils import nodes

#: The launch providers of sphinx-book-theme: a button is drawn for each one that is set.
PROVIDERS = ("binderhub_url", "jupyterhub_url", "colab_url", "deepnote_url", "jupyterlite_url")

#: A line of a code cell that installs packages into the kernel.
_PIP = re.compile(r"^\s*[%!]\s*pip\s+install\b", re.MULTILINE)


def repository_url(config):
    """The published address of the book's repository, or "" when it is not set."""
    url = (config.html_theme_options or {}).get("repository_url") or ""
    return url.strip()


def _config_inited(app, config):
    if repository_url(config):
        return
    opts = dict(config.html_theme_options or {})
    buttons = dict(opts.get("launch_buttons") or {})
    for key in PROVIDERS:
        buttons[key] = ""
    buttons["thebe"] = False
    opts["launch_buttons"] = buttons
    config.html_theme_options = opts


def _is_install_cell(node):
    classes = node.get("classes", [])
    if "cell" not in classes:
        return False
    if "tag_install" in classes:
        return True
    return any(
        _PIP.search(block.astext())
        for block in node.findall(nodes.literal_block)
        if "cell_input" in block.parent.get("classes", [])
    )


def _drop_install_cells(app, doctree, docname):
    if repository_url(app.config):
        return
    for cell in list(doctree.findall(nodes.container)):
        if _is_install_cell(cell):
            cell.parent.remove(cell)


def setup(app):
    app.connect("config-inited", _config_inited, priority=900)
    # at writing time, on the resolved copy of each page: a changed address needs no re-read
    app.connect("doctree-resolved", _drop_install_cells)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
