"""The package's layers: every import inside ``src/coastsph`` points to its own layer or a lower
one, and no module imports itself back through others (README, "The package")."""

from __future__ import annotations

import ast
from pathlib import Path

import coastsph

SRC = Path(coastsph.__file__).parent

# bottom to top; the root package (the public API) may import anything, nothing imports it
LAYERS = [
    ("config",),
    ("sph", "waves"),
    ("simulation", "design"),
    ("wavemakers", "probes"),
    ("case",),
    ("output",),
    ("app",),
]
LEVEL = {pkg: i for i, names in enumerate(LAYERS) for pkg in names}


def _modules() -> dict[str, Path]:
    mods = {}
    for f in SRC.rglob("*.py"):
        parts = list(f.relative_to(SRC.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        mods[".".join(parts)] = f
    return mods


def _imports(mod: str, path: Path, mods: dict) -> set[str]:
    pkg = mod.split(".") if path.name == "__init__.py" else mod.split(".")[:-1]
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = pkg[: len(pkg) - (node.level - 1)] if node.level else []
            name = ".".join(base + ([node.module] if node.module else []))
            cands = [name] + [f"{name}.{a.name}" for a in node.names]
        elif isinstance(node, ast.Import):
            cands = [a.name for a in node.names]
        else:
            continue
        # the deepest module each import names (a name imported from a package is that package)
        out.update(c for c in cands if c in mods and c != mod)
    return out


def _layer(mod: str) -> int | None:
    if mod == "coastsph._version":    # one constant, below everything
        return -1
    parts = mod.split(".")
    return LEVEL.get(parts[1]) if len(parts) > 1 else None


def test_every_subpackage_has_a_layer():
    pkgs = {p.name for p in SRC.iterdir() if (p / "__init__.py").exists()} - {"cases"}
    assert pkgs == set(LEVEL), f"packages without a layer: {pkgs ^ set(LEVEL)}"


def test_imports_point_down():
    mods = _modules()
    up = []
    for mod, path in mods.items():
        mine = _layer(mod)
        if mine is None:          # the root package: the public API on top of everything
            continue
        for t in _imports(mod, path, mods):
            theirs = _layer(t)
            if t == "coastsph" or (theirs is not None and theirs > mine):
                up.append(f"{mod} -> {t}")
    assert not up, "imports pointing up a layer:\n" + "\n".join(sorted(up))


def test_no_import_circles():
    mods = _modules()
    graph = {m: {t for t in _imports(m, p, mods) if not mods[t].name == "__init__.py"}
             for m, p in mods.items()}
    state: dict[str, int] = {}
    circles = []

    def visit(m, path):
        state[m] = 1
        for t in graph[m]:
            if state.get(t) == 1:
                circles.append(" -> ".join(path[path.index(t):] + [t]))
            elif t not in state:
                visit(t, path + [t])
        state[m] = 2

    for m in graph:
        if m not in state:
            visit(m, [m])
    assert not circles, "import circles:\n" + "\n".join(circles)
