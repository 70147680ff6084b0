"""Sphinx roles in the docstrings, read as plain code in the API reference.

The docstrings cross-reference with numpydoc's Sphinx roles (:func:`simulate`,
:class:`FixedPoint`), which mkdocstrings passes through as text: the rendered page would show
":func:" before the name.  This hook drops the role and keeps the name as code.
"""

from __future__ import annotations

import re

_ROLE = re.compile(r":(?:func|class|meth|mod|data|attr|exc|obj):(<code>)")


def on_page_content(html: str, page, config, files) -> str:
    return _ROLE.sub(r"\1", html)
