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
            lines += [f"   {_erratum_links(_no_test_names(ln))}" for ln in _doc(name, attr, obj)]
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


_FIELD_ALIAS = re.compile(r"^Alias for field number \d+$")
_SECTIONS = ("Parameters", "Attributes", "Other Parameters")


def _field_docs(cls):
    """``{name: (type, description lines)}`` from a class's numpydoc Parameters/Attributes."""
    doc = inspect.getdoc(cls) or ""
    lines = doc.splitlines()
    out, section, i = {}, None, 0
    while i < len(lines):
        line = lines[i]
        if i + 1 < len(lines) and set(lines[i + 1].strip()) == {"-"} and line.strip():
            section = line.strip() if line.strip() in _SECTIONS else None
            i += 2
            continue
        m = re.match(r"^(\w+)\s*:\s*(.*)$", line) if section else None
        if m:
            desc = []
            i += 1
            while i < len(lines) and (lines[i].startswith(" ") or not lines[i].strip()):
                if i + 1 < len(lines) and set(lines[i + 1].strip()) == {"-"}:
                    break
                desc.append(lines[i].strip())
                i += 1
            out.setdefault(m.group(1), (m.group(2).strip(), [d for d in desc if d]))
            continue
        i += 1
    return out


def _describe_attributes(app, what, name, obj, options, lines):
    """An attribute of a class (a NamedTuple's field, a dataclass's) without a docstring of its
    own is described on the API page by its entry in the class's Parameters or Attributes
    section, so that no attribute is listed bare (or as "Alias for field number 0")."""
    if what not in ("attribute", "property"):
        return
    text = [ln for ln in lines if ln.strip()]
    if text and not all(_FIELD_ALIAS.match(ln.strip()) for ln in text):
        return
    owner, _, attr = name.rpartition(".")
    module, _, cls_name = owner.rpartition(".")
    try:
        cls = getattr(importlib.import_module(module), cls_name)
    except (ImportError, AttributeError, ValueError):
        return
    found = _field_docs(cls).get(attr)
    if found is not None:
        kind, desc = found
        lines[:] = [(f"*{kind}* -- " if kind else "") + (" ".join(desc) or attr)]
        return
    sentence = _sentence_naming(cls, attr)
    if sentence:
        lines[:] = [sentence]


def _sentence_naming(cls, attr):
    """The first sentence of the class's description (before its sections) that names
    ``attr`` as inline code: the class docstrings describe their fields in prose."""
    doc = inspect.getdoc(cls) or ""
    head = re.split(r"\n\S[^\n]*\n-{3,}\n", doc)[0]
    text = " ".join(head.split())
    for sentence in re.split(r"(?<=[.;])\s+(?=[A-Z`(])", text):
        if f"``{attr}``" in sentence:
            sentence = sentence.rstrip(";")
            return sentence if sentence.endswith(".") else sentence + "."
    return None


def _paragraph(text):
    """A paragraph of reST-ish text: ``code`` and :role:`code` as literals, *x* as emphasis."""
    para = nodes.paragraph()
    for part in re.split(r"((?::\w+:)?``?[^`]+``?|\*[^*]+\*)", text):
        if not part:
            continue
        m = re.fullmatch(r"(?::\w+:)?``?~?([^`]+?)``?", part)
        if m:
            para += nodes.literal(m.group(1), m.group(1))
        elif part.startswith("*") and part.endswith("*") and len(part) > 2:
            para += nodes.emphasis(part[1:-1], part[1:-1])
        else:
            para += nodes.Text(part)
    return para


def _fill_bare_attributes(app, doctree):
    """autodoc emits no ``autodoc-process-docstring`` for an attribute without a docstring (a
    dataclass field, a NamedTuple field whose "Alias for field number" it drops), so such an
    entry is filled here, after reading, with the same description."""
    from sphinx import addnodes

    for desc in list(doctree.findall(addnodes.desc)):
        if desc.get("objtype") not in ("attribute", "property"):
            continue
        content = [c for c in desc.children if isinstance(c, addnodes.desc_content)]
        sigs = [c for c in desc.children if isinstance(c, addnodes.desc_signature)]
        if not content or not sigs or content[0].astext().strip():
            continue
        sig = sigs[0]
        name = f"{sig.get('module')}.{sig.get('fullname')}"
        lines = []
        _describe_attributes(app, "attribute", name, None, {}, lines)
        if not lines:
            continue
        content[0].append(_paragraph(lines[0]))


def _link_errata(app, what, name, obj, options, lines):
    """Each erratum mentioned in a docstring becomes a link to its entry on the errata page.

    The docstrings say "erratum E7" in plain text, so that ``help()`` reads well; on the API
    page the same words link to ``erratum-e7`` (the label the errata page gives each entry),
    as every other page of the book does.
    """
    lines[:] = [_erratum_links(_no_test_names(line)) for line in lines]


#: A test file named in a docstring, as inline code or bare (``tests/test_x.py::test_y``).
_TEST_FILE = re.compile(r"(``)?\btests/test_\w+\.py(?:::\w+)?(?(1)``)")


def _no_test_names(line):
    """The docstrings name the test that holds a claim, for a developer reading ``help()``; on
    the book's API pages, as everywhere in the book, the reader sees "the test suite" instead
    (the tests are listed in one folded "How this is checked" per page, not in the prose)."""
    return _TEST_FILE.sub("the test suite", line)


def _erratum_links(line):
    parts = re.split(r"(``[^`]*``)", line)  # leave inline literals alone
    parts[::2] = [
        _ERRATUM.sub(lambda m: f":ref:`E{m.group(1)} <erratum-e{m.group(1)}>`", p)
        for p in parts[::2]
    ]
    return "".join(parts)


def setup(app):
    app.connect("autodoc-process-docstring", _describe_attributes)
    app.connect("doctree-read", _fill_bare_attributes)
    app.connect("autodoc-process-docstring", _link_errata)
    app.add_directive("autodata-all", AutodataAll)
    app.add_directive("api-part", ApiPart)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
