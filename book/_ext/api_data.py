"""``.. autodata-all:: MODULE``: an entry for every constant in ``MODULE.__all__``.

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
import sys

from docutils import nodes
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
            lines += [f"   {ln}" for ln in _doc(name, attr, obj)]
            lines.append("")
        container = nodes.container()
        self.state.nested_parse(StringList(lines, source=f"autodata-all {name}"), 0, container)
        return container.children


def setup(app):
    app.add_directive("autodata-all", AutodataAll)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
