"""A Sphinx extension of the course's site (website/_config.yml loads it).

sphinx-thebe adds its inline configuration script after the HTML builder has started, so Sphinx
lists it twice on every page and the browser reports "Identifier 'THEBE_JS_URL' has already been
declared". Each page keeps one copy of each script.
"""


def _unique_scripts(app, pagename, templatename, context, doctree):
    seen, scripts = set(), []
    for script in context.get("script_files", []):
        # the copies differ only in an empty filename: None once, "" the other time
        key = (getattr(script, "filename", None) or "", repr(sorted(getattr(script, "attributes", {}).items())))
        if key not in seen:
            seen.add(key)
            scripts.append(script)
    # in place: the list is the builder's, and later handlers (MathJax) still add to it
    context["script_files"][:] = scripts


def setup(app):
    app.connect("html-page-context", _unique_scripts, priority=100)  # before any handler that returns a template
    return {"parallel_read_safe": True, "parallel_write_safe": True}
