"""The rooms' import rules (docs/design.md): each room imports only from rooms to its left.

netspec (the language) <- compiler (graphs, CasADi, the plant's expressions) <- runtime (backends,
the closed loop, measures, optimizer) <- runtime.cli (the command line, the top). Every import is
checked, including those inside functions.
"""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

#: room -> modules it must never import (prefixes)
FORBIDDEN = {
    "netspec": ("compiler", "runtime", "casadi", "pybullet", "opensim"),
    "compiler": ("runtime", "pybullet", "opensim"),
    "runtime": ("runtime.cli",),
}


def imports_of(path: Path) -> list[tuple[int, str]]:
    tree = ast.parse(path.read_text(), str(path))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.append((node.lineno, node.module))
    return found


def _violations(room: str) -> list[str]:
    bad = []
    for path in sorted((ROOT / room).rglob("*.py")):
        if path == ROOT / "runtime" / "cli.py":
            continue
        for line, module in imports_of(path):
            if any(module == f or module.startswith(f + ".") for f in FORBIDDEN[room]):
                bad.append(f"{path.relative_to(ROOT)}:{line}: imports {module}")
    return bad


@pytest.mark.parametrize("room", sorted(FORBIDDEN))
def test_rooms_import_only_to_their_left(room):
    assert _violations(room) == []


def test_the_checker_sees_a_violation(tmp_path, monkeypatch):
    """The rule can fail: a module of netspec that imports casadi is reported."""
    (tmp_path / "netspec").mkdir()
    (tmp_path / "netspec" / "bad.py").write_text("def f():\n    import casadi\n")
    monkeypatch.setattr(__import__(__name__), "ROOT", tmp_path, raising=False)
    globals()["ROOT"], old = tmp_path, ROOT
    try:
        assert _violations("netspec") == ["netspec/bad.py:2: imports casadi"]
    finally:
        globals()["ROOT"] = old
