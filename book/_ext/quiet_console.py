"""No console error on any page of the book (``tests/test_browser.py`` checks it).

Two errors the themes log on every page, removed here:

1. ``Identifier 'THEBE_JS_URL' has already been declared``: each ``<script>`` once.

sphinx-thebe adds its configuration (an inline ``const THEBE_JS_URL = ...``) on
``env-before-read-docs``, both to Sphinx's registry and to the HTML builder, and the builder
ends up with it twice; sphinx-togglebutton's inline configuration is doubled the same way.  A
``const`` declared twice is a JavaScript error on every page, which stops the rest of that
script.  This extension removes the repeats from each page's script list (same file or same
inline body, same attributes), keeping the first, so the page's order is unchanged.  (An
inline script's empty filename is ``None`` in one copy and ``""`` in the other, which is why
Sphinx's own check for repeats lets it through.)

2. ``Got invalid theme mode: . Resetting to auto.``: pydata-sphinx-theme's page template
   writes the context value ``default_mode`` into the page and its script reports an empty
   one as an error; nothing sets it.  It is set to ``auto`` (the reader's light or dark
   preference, what the empty value falls back to), so the pages look as before.
"""


def _key(js):
    attrs = getattr(js, "attributes", {}) or {}
    # an inline script's filename is None from one caller and "" from another: the same script
    return (
        str(getattr(js, "filename", js) or ""),
        tuple(sorted((k, str(v)) for k, v in attrs.items())),
    )


def _dedupe(app, pagename, templatename, context, doctree):
    scripts = context.get("script_files")
    if not scripts:
        return
    seen, kept = set(), []
    for js in scripts:
        key = _key(js)
        if key not in seen:
            seen.add(key)
            kept.append(js)
    if len(kept) != len(scripts):
        scripts[:] = kept  # in place: Sphinx restores its own list from a copy after the page


def _default_mode(app, config):
    context = dict(config.html_context or {})
    context.setdefault("default_mode", "auto")
    config.html_context = context


def setup(app):
    app.connect("config-inited", _default_mode, priority=900)
    app.connect("html-page-context", _dedupe, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
