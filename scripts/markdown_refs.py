"""Rewrite the Sphinx roles of docstrings (:func:`x`) as mkdocstrings cross-references.

    .venv/bin/python scripts/markdown_refs.py swarm_abm/some_module.py ...

The API pages are Markdown (mkdocstrings), where a role shows as raw text. Each role
becomes a Markdown cross-reference: ``:func:`simulate``` -> ``[`simulate`][]`` (found from
the docstring's own scope, ``scoped_crossrefs`` in mkdocs.yml), ``:class:`~a.b.C``` ->
``[`C`][a.b.C]``, a relative ``:mod:`.page``` -> its full name. Safe to run again: a file
without roles is left as it is. ``mkdocs build --strict`` then fails on any reference that
does not resolve, and on any role left (docs/hooks.py).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROLE = re.compile(r":(?:py:)?(?:func|class|meth|mod|data|attr|exc|obj):`([^`]+)`")


def module_of(path: Path) -> str:
    """The dotted module name of a file of the package (``swarm_abm/dashboard/page.py``)."""
    parts = list(path.with_suffix("").parts)
    start = parts.index("swarm_abm")
    parts = parts[start:]
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def reference(target: str, module: str, is_package: bool) -> str:
    """The Markdown cross-reference of one role's target, read in ``module``."""
    short = target.startswith("~")
    target = target.lstrip("~")
    if target.startswith("."):
        package = module if is_package else module.rpartition(".")[0]
        target = f"{package}.{target.lstrip('.')}"
        return f"[`{target.removeprefix(package + '.')}`][{target}]"
    if short:
        return f"[`{target.rpartition('.')[2]}`][{target}]"
    return f"[`{target}`][]"


def convert(path: Path) -> int:
    """Rewrite the roles in ``path``; return how many there were."""
    text = path.read_text()
    module, is_package = module_of(path), path.name == "__init__.py"
    new, count = ROLE.subn(lambda m: reference(m.group(1), module, is_package), text)
    if count:
        path.write_text(new)
    return count


if __name__ == "__main__":
    for name in sys.argv[1:]:
        print(f"{name}: roles rewritten: {convert(Path(name))}")
