"""Markdown for the reports (the study's summary and statistics pages, the verification
report): the one table builder and the templates shipped with the package.

A template is a Markdown file under a package's ``templates/`` folder with
:meth:`str.format` fields (``{name}``, ``{value:.3g}``; a literal brace is doubled); the
prose lives there, the numbers come from the code.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache
from importlib import resources
from typing import Any

__all__ = ["markdown_table", "render_template", "template"]


def markdown_table(
    header: Sequence[Any], rows: Sequence[Sequence[Any]], align: str | None = None
) -> str:
    """A Markdown table (no trailing newline); a literal ``|`` in a cell (as in ``|F|``) is
    escaped. ``align``: one letter per column, ``l`` (default) or ``r`` (right-aligned)."""

    def line(cells: Sequence[Any]) -> str:
        return "| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |"

    align = align or "l" * len(header)
    if len(align) != len(header) or set(align) - {"l", "r"}:
        raise ValueError(f"align = {align!r}: one of l or r per column ({len(header)})")
    rule = "|" + "".join("---:|" if a == "r" else "---|" for a in align)
    return "\n".join([line(header), rule, *(line(r) for r in rows)])


@cache
def template(package: str, name: str) -> str:
    """The text of template ``name`` (without ``.md``) of ``package`` (e.g.
    ``"hsrdyna.verification"``), from its ``templates/`` folder."""
    return (resources.files(package) / "templates" / f"{name}.md").read_text(encoding="utf-8")


def render_template(package: str, name: str, **fields: Any) -> str:
    """Template ``name`` of ``package`` with its fields filled in."""
    return template(package, name).format(**fields)
