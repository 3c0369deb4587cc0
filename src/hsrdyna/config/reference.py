"""The configuration reference (``config/README.md``), generated from the JSON schema.

:func:`config_reference` is a pure function from the parsed schema to Markdown: one table per
section with every key's dotted name, unit, default, allowed values and description. The unit
is the first ``[...]`` of the key's description (the schema writes every unit that way); the
allowed values come from the schema's ``type``, ``enum``, ``minimum``, ``exclusiveMinimum``,
``maximum``, ``exclusiveMaximum``, ``minItems`` and ``items``. The committed file is tested to
equal the generated text, so it cannot drift from the schema. Regenerate it with::

    hsrdyna config-reference --output config/README.md
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

__all__ = ["REGENERATE", "allowed_values", "config_reference", "format_value", "unit_of"]

#: The one command that regenerates the committed reference.
REGENERATE = "hsrdyna config-reference --output config/README.md"

_UNIT = re.compile(r"\[([^\[\]]+)\]")
#: Lists longer than this are shown as first, second, ..., last (n values).
_MAX_LIST = 6


def unit_of(description: str) -> str:
    """The unit of a key: the first ``[...]`` of its description, or ``"-"`` if none.

    >>> unit_of("Car body mass, full vehicle [kg].")
    'kg'
    """
    match = _UNIT.search(description)
    return match.group(1) if match else "-"


def format_value(value: Any) -> str:
    """A schema value as it would be written in a YAML config (``null``, ``true``, numbers).

    >>> format_value(1.34e6), format_value(None), format_value([0.5, 1.0])
    ('1.34e+06', 'null', '[0.5, 1]')
    """
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        short = f"{value:g}"
        return short if float(short) == value else repr(value)
    if isinstance(value, Sequence) and not isinstance(value, str):
        items = [format_value(v) for v in value]
        if len(items) > _MAX_LIST:
            items = [items[0], items[1], "…", items[-1]]
            return f"[{', '.join(items)}] ({len(value)} values)"
        return f"[{', '.join(items)}]"
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k}: {format_value(v)}" for k, v in value.items()) + "}"
    return str(value)


def _bounds(node: Mapping[str, Any]) -> list[str]:
    out = []
    for key, sign in (
        ("exclusiveMinimum", ">"),
        ("minimum", "≥"),
        ("exclusiveMaximum", "<"),
        ("maximum", "≤"),
    ):
        if key in node:
            out.append(f"{sign} {format_value(node[key])}")
    return out


def allowed_values(node: Mapping[str, Any]) -> str:
    """What a key accepts, in words, from its schema node.

    >>> allowed_values({"type": "number", "exclusiveMinimum": 0, "maximum": 0.5})
    'number > 0, ≤ 0.5'
    >>> allowed_values({"type": ["number", "null"], "exclusiveMinimum": 0})
    'number > 0, or null'
    """
    if "enum" in node:
        return "one of " + ", ".join(f"`{format_value(v)}`" for v in node["enum"])
    if "const" in node:
        return f"`{format_value(node['const'])}`"
    for key in ("oneOf", "anyOf"):
        if key in node:
            return " or ".join(allowed_values(sub) for sub in node[key])
    types = node.get("type", "any")
    types = [types] if isinstance(types, str) else list(types)
    nullable = "null" in types
    types = [t for t in types if t != "null"]
    words = {"number": "number", "integer": "integer", "boolean": "true or false"}
    parts = []
    for t in types:
        if t == "array":
            items = node.get("items", {})
            what = allowed_values(items) if items else "any"
            count = f" (at least {node['minItems']})" if "minItems" in node else ""
            parts.append(f"list{count} of: {what}")
        elif t == "string":
            parts.append("text")
        elif t == "object" and "properties" in node:
            parts.append("mapping with keys " + ", ".join(f"`{k}`" for k in node["properties"]))
        else:
            parts.append(words.get(t, t))
    text = " or ".join(parts)
    bounds = _bounds(node)
    if bounds:
        text += " " + ", ".join(bounds)
    if nullable:
        text += ", or null"
    return text


def _cell(text: str) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def _leaves(node: Mapping[str, Any], path: list[str]) -> Iterator[tuple[str, Mapping[str, Any]]]:
    for name, child in node.get("properties", {}).items():
        if child.get("type") == "object" and "properties" in child:
            yield from _leaves(child, [*path, name])
        else:
            yield ".".join([*path, name]), child


def config_reference(schema: Mapping[str, Any]) -> str:
    """The Markdown reference of every configuration key of ``schema``.

    Parameters
    ----------
    schema : mapping
        The parsed JSON schema of a configuration (``hsrdyna.config.loader.schema()``): an object
        whose properties are the sections, each an object of keys (nested objects give
        dotted keys such as ``track.rail.youngs_modulus``).

    Returns
    -------
    str
        Markdown, ending with a newline.
    """
    lines = [
        "# Configuration reference",
        "",
        "Generated from the configuration schema (`src/hsrdyna/config/schema.yaml`) by "
        f"`{REGENERATE}`;",
        "do not edit by hand (a test checks that this file equals the generated text).",
        "",
        _cell(schema.get("description", "")),
        "",
        "Units are SI unless the key or the unit column says otherwise. A config file gives any",
        "subset of these keys (the others keep their defaults): `hsrdyna run --config FILE`,",
        "`hsrdyna run --set dotted.key=VALUE`, `hsrdyna.load_config(path, overrides={...})`, or",
        "`snakemake --configfile FILE` for a study. Beyond the per-key ranges below, the loader",
        "refuses inconsistent combinations of keys with a message naming the key, the value and",
        "what is allowed.",
        "",
    ]
    for section, node in schema.get("properties", {}).items():
        lines += [f"## `{section}`", "", _cell(node.get("description", "")), ""]
        lines += ["| key | unit | default | allowed | description |", "|---|---|---|---|---|"]
        leaves = _leaves(node, [section]) if "properties" in node else [(section, node)]
        for key, leaf in leaves:
            description = leaf.get("description", "")
            default = format_value(leaf["default"]) if "default" in leaf else "(required)"
            cells = [
                f"`{key}`",
                unit_of(description),
                f"`{default}`",
                allowed_values(leaf),
                description,
            ]
            lines.append("| " + " | ".join(_cell(c) for c in cells) + " |")
        lines.append("")
    return "\n".join(lines)
