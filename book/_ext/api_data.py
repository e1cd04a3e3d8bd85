"""The API pages' generated entries: ``autodata-all`` and ``api-part``.

``.. api-part:: PACKAGE`` with ``:modules: A B ...``: an entry, under the package's own
dotted name (``twoport.design_impedance``), for every function and class of
``PACKAGE.__all__`` defined in one of the modules named, in ``__all__``'s order.  The core
re-exports about a hundred names from a dozen modules; one page per group of modules keeps
each page short, and the lists follow the code (a new name of ``__all__`` appears on the page
of the module that defines it; ``tests/test_api_page.py`` checks that every public name has
an entry).

``.. autodata-all:: MODULE``: an entry for every constant in ``MODULE.__all__``.

autodoc's ``automodule :members:`` documents the classes and functions a
package re-exports, but not its re-exported constants (a float or a dict
carries no record of the module that defined it), so they would get no
anchor on the API page.  This directive lists them from ``__all__`` at build
time, so the page follows the code (the toy's constants included), with the
``#:`` comment of the module that defines each one (found among the loaded
modules of the same package).
"""

import importlib
import inspect
import re
import sys

from docutils import nodes
from docutils.parsers.rst import directives
from docutils.statemachine import StringList
from sphinx.pycode import ModuleAnalyzer
from sphinx.util.docutils import SphinxDirective


def _doc(package, attr, obj):
    """The ``#:`` comment of ``attr`` in the module of ``package`` that defines ``obj``."""
    root = package.split(".")[0]
    for name, mod in sorted(sys.modules.items()):
        if not name.startswith(root) or getattr(mod, attr, None) is not obj:
            continue
        try:
            docs = ModuleAnalyzer.for_module(name).find_attr_docs()
        except Exception:  # a module without source (a namespace package)
            continue
        if ("", attr) in docs:
            return list(docs[("", attr)])
    return []


class AutodataAll(SphinxDirective):
    required_arguments = 1

    def run(self):
        name = self.arguments[0]
        mod = importlib.import_module(name)
        lines = []
        for attr in getattr(mod, "__all__", []):
            obj = getattr(mod, attr)
            if inspect.isclass(obj) or inspect.isroutine(obj) or inspect.ismodule(obj):
                continue
            lines += [f".. py:data:: {attr}", f"   :module: {name}"]
            text = repr(obj)
            if len(text) <= 80:
                lines.append(f"   :value: {text}")
            lines.append("")
            lines += [f"   {_erratum_links(ln)}" for ln in _doc(name, attr, obj)]
            lines.append("")
        container = nodes.container()
        self.state.nested_parse(StringList(lines, source=f"autodata-all {name}"), 0, container)
        return container.children


def _defined_in(obj, modules):
    home = getattr(obj, "__module__", "") or ""
    return any(home == m or home.startswith(m + ".") for m in modules)


class ApiPart(SphinxDirective):
    required_arguments = 1
    option_spec = {"modules": directives.unchanged_required}

    def run(self):
        name = self.arguments[0]
        mod = importlib.import_module(name)
        wanted = self.options["modules"].split()
        lines = [f".. currentmodule:: {name}", ""]
        for attr in getattr(mod, "__all__", []):
            obj = getattr(mod, attr)
            if not _defined_in(obj, wanted):
                continue
            if inspect.isclass(obj):
                lines += [f".. autoclass:: {attr}", "   :members:", "   :undoc-members:", ""]
            elif inspect.isroutine(obj):
                lines += [f".. autofunction:: {attr}", ""]
        container = nodes.container()
        self.state.nested_parse(StringList(lines, source=f"api-part {name}"), 0, container)
        return container.children


#: An erratum's name in a docstring ("E7", "erratum E13"), outside inline literals.
_ERRATUM = re.compile(r"(?<![\w`<-])E(1[0-3]|[1-9])(?![\w`>])")


def _link_errata(app, what, name, obj, options, lines):
    """Each erratum mentioned in a docstring becomes a link to its entry on the errata page.

    The docstrings say "erratum E7" in plain text, so that ``help()`` reads well; on the API
    page the same words link to ``erratum-e7`` (the label the errata page gives each entry),
    as every other page of the book does.
    """
    lines[:] = [_erratum_links(line) for line in lines]


def _erratum_links(line):
    parts = re.split(r"(``[^`]*``)", line)  # leave inline literals alone
    parts[::2] = [
        _ERRATUM.sub(lambda m: f":ref:`E{m.group(1)} <erratum-e{m.group(1)}>`", p)
        for p in parts[::2]
    ]
    return "".join(parts)


def setup(app):
    app.connect("autodoc-process-docstring", _link_errata)
    app.add_directive("autodata-all", AutodataAll)
    app.add_directive("api-part", ApiPart)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
