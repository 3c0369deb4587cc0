"""config/README.md is generated from the schema and equals the generated text."""

from __future__ import annotations

from pathlib import Path

from hsrdyna.config import reference as ref
from hsrdyna.config.loader import schema

COMMITTED = Path(__file__).parents[1] / "config" / "README.md"


def test_committed_config_reference_equals_the_generated_one():
    assert COMMITTED.read_text(encoding="utf-8") == ref.config_reference(schema()), (
        f"config/README.md is out of date with the schema; regenerate it: {ref.REGENERATE}"
    )


def _leaves(node, path=()):
    for name, child in node.get("properties", {}).items():
        if child.get("type") == "object" and "properties" in child:
            yield from _leaves(child, (*path, name))
        else:
            yield ".".join((*path, name)), child


def test_every_schema_key_has_a_row_with_its_default():
    text = ref.config_reference(schema())
    rows = {line.split(" | ")[0].strip("| `"): line for line in text.splitlines() if "| `" in line}
    for key, node in _leaves(schema()):
        assert key in rows, key
        assert f"`{ref.format_value(node['default'])}`" in rows[key], key


def test_reference_of_a_small_schema_gives_units_defaults_and_ranges():
    small = {
        "description": "A test schema.",
        "properties": {
            "a": {
                "description": "Section A.",
                "type": "object",
                "properties": {
                    "mass": {
                        "description": "Mass [kg].",
                        "type": "number",
                        "exclusiveMinimum": 0,
                        "default": 1.5e3,
                    },
                    "mode": {
                        "description": "Mode.",
                        "type": "string",
                        "enum": ["x", "y"],
                        "default": "x",
                    },
                    "k": {
                        "description": "A | pipe [N/m].",
                        "type": ["number", "null"],
                        "minimum": 0,
                        "maximum": 2,
                        "default": None,
                    },
                    "inner": {
                        "type": "object",
                        "properties": {
                            "n": {
                                "description": "Count.",
                                "type": "integer",
                                "minimum": 1,
                                "default": 3,
                            }
                        },
                    },
                    "defects": {
                        "description": "Defects.",
                        "type": "array",
                        "default": [],
                        "items": {"type": "object", "properties": {"kind": {}, "position": {}}},
                    },
                },
            }
        },
    }
    text = ref.config_reference(small)
    assert "## `a`" in text and "A test schema." in text
    assert "| `a.mass` | kg | `1500` | number > 0 | Mass [kg]. |" in text
    assert "| `a.mode` | - | `x` | one of `x`, `y` | Mode. |" in text
    assert "| `a.k` | N/m | `null` | number ≥ 0, ≤ 2, or null | A \\| pipe [N/m]. |" in text
    assert "| `a.inner.n` | - | `3` | integer ≥ 1 | Count. |" in text
    assert "list of: mapping with keys `kind`, `position`" in text
    assert text.endswith("\n") and ref.REGENERATE in text


def test_format_value_keeps_every_digit():
    assert ref.format_value(2.7824939034064013) == "2.7824939034064013"
    assert ref.format_value(6.0e7) == "6e+07" and ref.format_value(True) == "true"
    assert ref.format_value(list(range(10))) == "[0, 1, …, 9] (10 values)"


def test_main_writes_the_reference_atomically(tmp_path):
    out = tmp_path / "README.md"
    from hsrdyna.cli import main

    assert main(["config-reference", "--output", str(out)]) == 0
    assert out.read_text(encoding="utf-8") == ref.config_reference(schema())
    assert list(tmp_path.iterdir()) == [out]
