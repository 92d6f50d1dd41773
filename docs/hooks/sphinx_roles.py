"""MkDocs hook: Sphinx cross-reference roles in docstrings shown as plain code.

Some docstrings name objects as ``:func:`name``` (Sphinx style); Markdown renders that as the
text ":func:" before the code span. This drops the role prefix from the rendered API pages, so
the name reads as code, as elsewhere in the docstrings.
"""

from __future__ import annotations

import re

_ROLE = re.compile(r":(?:func|mod|class|data|meth|attr|obj|exc):(<code>)")


def on_page_content(html, page, config, files):
    """Strip ``:role:`` prefixes of code spans (mkdocs event)."""
    return _ROLE.sub(r"\1", html)
