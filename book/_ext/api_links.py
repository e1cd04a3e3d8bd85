"""Each library name in inline code (``tp.NAME``, ``sim.NAME``, ``toy.NAME``) links to the API.

The chapters and the equation index name library functions the way a reader
types them, ``tp.design_impedance`` (with ``import twoport as tp``), in plain
inline code.  After Sphinx has resolved references (``doctree-resolved``),
this transform wraps each such literal whose name the API page documents (an
object of the Python domain, ``twoport.design_impedance``) in a link to its
entry, so a name in the prose is one click from its docstring and the page
source stays as a reader would write it.  A name the API page does not
document (a private helper, a typo) stays plain text, and
``tests/test_built_book.py`` checks that every public name cited is a link.
"""

import inspect
import re

from docutils import nodes

#: The core's API page; it carries a plain anchor ``twoport.defaults`` (a module of
#: ``twoport.__all__`` without an automodule entry of its own; the others have theirs).
API_PAGE = "book/api_core"


def _modules_in_all():
    import twoport

    return {f"twoport.{n}" for n in twoport.__all__ if inspect.ismodule(getattr(twoport, n))}

#: The chapters' import names: ``import twoport as tp``, ``from twoport import sampled as sim``,
#: ``from twoport import general as g``, ``from twoport import toy``.
ALIASES = {
    "tp": "twoport",
    "twoport": "twoport",
    "sim": "twoport.sampled",
    "g": "twoport.general",
    "toy": "twoport.toy",
}

#: ``alias.NAME`` or ``alias.sub.NAME``, optionally called and read: ``tp.f(...).feasible``.
_NAME = re.compile(r"^(tp|twoport|sim|g|toy)\.([A-Za-z_][\w.]*?)(?:\(.*\)(?:\.\w+)*)?$")


def _link_names(app, doctree, docname):
    domain = app.env.get_domain("py")
    # (docname, anchor) of every documented object and module
    targets = {name: (e.docname, e.node_id) for name, e in domain.objects.items()}
    targets.update({name: (e.docname, e.node_id) for name, e in domain.modules.items()})
    modules = _modules_in_all() if API_PAGE in app.env.all_docs else set()
    for lit in list(doctree.findall(nodes.literal)):
        if isinstance(lit.parent, nodes.reference):
            continue
        m = _NAME.match(lit.astext())
        if not m:
            continue
        target = ALIASES[m.group(1)] + "." + m.group(2)
        if target in targets:
            where, anchor = targets[target]
        elif target in modules:
            where, anchor = API_PAGE, target  # a module of __all__: the page's own anchor
        else:
            continue
        uri = app.builder.get_relative_uri(docname, where) + "#" + anchor
        ref = nodes.reference("", "", internal=True, refuri=uri, reftitle=target)
        lit.replace_self(ref)
        ref.append(lit)


def setup(app):
    app.connect("doctree-resolved", _link_names)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
