"""The package's structure (issue 19), checked from the source with ``ast``:

* at most 10 modules directly in ``src/hsrdyna/`` (the rest is grouped into subpackages);
* no module over 700 lines;
* no import cycle between modules, counting the imports inside functions too (only imports
  under ``if TYPE_CHECKING:`` are left out: they never run);
* no ``if __name__ == "__main__"`` block and no ``__main__.py`` outside :mod:`hsrdyna.cli`,
  except the kernel build (:mod:`hsrdyna.kernels.build`, run by the kernel loader in a
  subprocess).

Each check returns what offends it (a module, a cycle), so a failure names the culprit; the
last tests run the checks on a small package built to break every rule.
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "hsrdyna"
MAX_TOP_LEVEL = 10
MAX_LINES = 700
#: the modules allowed a ``__main__`` block outside the command-line package
MAIN_ALLOWED = {"hsrdyna.kernels.build"}


def modules(root: Path) -> dict[str, Path]:
    """Every module of the package at ``root``: dotted name -> file."""
    out = {}
    for path in sorted(root.rglob("*.py")):
        parts = [root.name, *path.relative_to(root).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _imports(tree: ast.AST):
    """Every import node of ``tree`` (at any depth), except those under TYPE_CHECKING."""
    stack = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.If) and _is_type_checking(node):
            stack.extend(node.orelse)
            continue
        if isinstance(node, ast.Import | ast.ImportFrom):
            yield node
        stack.extend(ast.iter_child_nodes(node))


def imports_of(name: str, path: Path, known: set[str]) -> set[str]:
    """The package's modules that module ``name`` imports (the named module itself, not the
    packages above it that Python loads on the way)."""
    is_pkg = path.name == "__init__.py"
    out = set()
    for node in _imports(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name in known)
            continue
        if node.level:
            base = name.split(".") if is_pkg else name.split(".")[:-1]
            base = base[: len(base) - node.level + 1]
            target = ".".join(base + ([node.module] if node.module else []))
        else:
            target = node.module or ""
        for alias in node.names:
            if f"{target}.{alias.name}" in known:
                out.add(f"{target}.{alias.name}")
            elif target in known:
                out.add(target)
    out.discard(name)
    return out


def import_graph(root: Path) -> dict[str, set[str]]:
    mods = modules(root)
    known = set(mods)
    return {name: imports_of(name, path, known) for name, path in mods.items()}


def import_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    cycles: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return cycles


def top_level_modules(root: Path) -> list[str]:
    return sorted(p.name for p in root.glob("*.py"))


def long_modules(root: Path, limit: int = MAX_LINES) -> dict[str, int]:
    out = {}
    for name, path in modules(root).items():
        n = len(path.read_text().splitlines())
        if n > limit:
            out[name] = n
    return out


def _has_main_block(tree: ast.Module) -> bool:
    for node in tree.body:
        if isinstance(node, ast.If) and isinstance(node.test, ast.Compare):
            names = {n.id for n in ast.walk(node.test) if isinstance(n, ast.Name)}
            consts = {n.value for n in ast.walk(node.test) if isinstance(n, ast.Constant)}
            if "__name__" in names and "__main__" in consts:
                return True
    return False


def side_entrances(root: Path, allowed: set[str] = MAIN_ALLOWED) -> list[str]:
    """Modules outside ``<root>.cli`` with a ``__main__`` block or named ``__main__``."""
    cli = f"{root.name}.cli"
    out = []
    for name, path in modules(root).items():
        if name == cli or name.startswith(cli + ".") or name in allowed:
            continue
        if path.name == "__main__.py" or _has_main_block(ast.parse(path.read_text())):
            out.append(name)
    return out


# --------------------------------------------------------------------------------------------


def test_at_most_ten_modules_directly_in_the_package():
    top = top_level_modules(PACKAGE)
    assert len(top) <= MAX_TOP_LEVEL, f"{len(top)} modules in src/hsrdyna/: {top}"


def test_no_module_is_longer_than_700_lines():
    assert not long_modules(PACKAGE), f"modules over {MAX_LINES} lines: {long_modules(PACKAGE)}"


def test_no_import_cycle():
    cycles = import_cycles(import_graph(PACKAGE))
    assert not cycles, f"import cycles: {cycles}"


def test_no_side_entrance_outside_the_command_line():
    assert not side_entrances(PACKAGE), f"__main__ outside hsrdyna.cli: {side_entrances(PACKAGE)}"


def test_the_expected_subpackages_exist_and_room_is_left_for_soil():
    subpackages = {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").is_file()}
    expected = {"cli", "config", "kernels", "model", "outputs", "physics", "plot", "solver"}
    assert expected | {"steady", "study", "verification"} <= subpackages
    # a soil/ subpackage (Part III) slots in beside these: nothing at top level is named soil
    assert not (PACKAGE / "soil.py").exists()


def test_the_checks_find_what_breaks_the_rules(tmp_path):
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "sub" / "__init__.py").write_text("")
    # a cycle through an import inside a function, and a relative import
    (pkg / "sub" / "a.py").write_text("def f():\n    from pkg.sub import b\n")
    (pkg / "sub" / "b.py").write_text("from .a import f\n")
    # not a cycle: a TYPE_CHECKING import
    (pkg / "sub" / "c.py").write_text(
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from pkg.sub.d import X\n"
    )
    (pkg / "sub" / "d.py").write_text("from pkg.sub import c\nX = 1\n")
    (pkg / "long.py").write_text("x = 1\n" * (MAX_LINES + 1))
    (pkg / "tool.py").write_text('if __name__ == "__main__":\n    pass\n')
    (pkg / "sub" / "__main__.py").write_text("")
    for i in range(MAX_TOP_LEVEL):
        (pkg / f"m{i}.py").write_text("")
    assert import_cycles(import_graph(pkg)) == [["pkg.sub.a", "pkg.sub.b"]]
    assert long_modules(pkg) == {"pkg.long": MAX_LINES + 1}
    assert side_entrances(pkg, allowed=set()) == ["pkg.sub.__main__", "pkg.tool"]
    assert len(top_level_modules(pkg)) > MAX_TOP_LEVEL
