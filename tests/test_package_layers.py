"""The packages import only downwards, in the order that docs/architecture.md gives (its ``layers`` block):
a module may import from its own layer and from the layers listed above it, never from one below it."""

from __future__ import annotations

import ast
import re
from pathlib import Path

from ros_helpers import REPO_ROOT

ARCHITECTURE = REPO_ROOT / "docs" / "architecture.md"
PACKAGES = ("hooksim_core", "hooksim_ros")


def documented_layers() -> list[list[str]]:
    """The layers of docs/architecture.md, lowest first: each line of its ``layers`` block is one layer, a
    comma-separated list of modules or packages (a package stands for everything in it)."""
    text = ARCHITECTURE.read_text(encoding="utf-8")
    block = re.search(r"```layers\n(.*?)```", text, re.S)
    assert block, "docs/architecture.md has no ```layers block"
    lines = [line.split("#")[0].strip() for line in block.group(1).splitlines()]
    return [[name.strip() for name in line.split(",")] for line in lines if line]


def layer_of(module: str, layers: list[list[str]]) -> int | None:
    """The index of the layer that holds ``module`` (the longest matching package wins; a top-level package
    name stands for its ``__init__`` only), None if none does."""
    best: tuple[int, int] | None = None
    for index, names in enumerate(layers):
        for name in names:
            if module == name or ("." in name and module.startswith(name + ".")):
                if best is None or len(name) > best[0]:
                    best = (len(name), index)
    return None if best is None else best[1]


def module_name(path: Path) -> str:
    parts = list(path.relative_to(REPO_ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imported_modules(path: Path, module: str) -> set[str]:
    """Every hooksim module that ``path`` imports, at the top or inside a function."""
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")
                base = ".".join([*parts[: len(parts) - node.level + 1], base]).strip(".")
            # "from pkg import name": name is a module of pkg or a name defined in pkg
            for alias in node.names:
                found.add(f"{base}.{alias.name}" if _is_module(f"{base}.{alias.name}") else base)
    return {name for name in found if name.split(".")[0] in PACKAGES}


def _is_module(name: str) -> bool:
    path = REPO_ROOT.joinpath(*name.split("."))
    return path.with_suffix(".py").is_file() or (path / "__init__.py").is_file()


def sources() -> list[Path]:
    return sorted(p for package in PACKAGES for p in (REPO_ROOT / package).rglob("*.py"))


def test_every_module_has_a_documented_layer() -> None:
    layers = documented_layers()
    missing = [module_name(p) for p in sources() if layer_of(module_name(p), layers) is None]
    assert not missing, f"modules in no layer of docs/architecture.md: {missing}"


def test_no_import_runs_upwards() -> None:
    layers = documented_layers()
    upward = []
    for path in sources():
        module = module_name(path)
        own = layer_of(module, layers)
        for target in sorted(imported_modules(path, module)):
            theirs = layer_of(target, layers)
            if theirs is not None and own is not None and theirs > own:
                upward.append(f"{module} (layer {own}) imports {target} (layer {theirs})")
    assert not upward, "imports against the order of docs/architecture.md:\n" + "\n".join(upward)


def test_the_check_finds_an_upward_import(tmp_path: Path) -> None:
    """The checker itself: a model module that imports the command line is caught."""
    layers = documented_layers()
    fake = REPO_ROOT / "hooksim_core" / "model" / "fake.py"
    source = tmp_path / "fake.py"
    source.write_text("def f():\n    from hooksim_core.cli import main\n    return main\n", encoding="utf-8")
    targets = imported_modules(source, module_name(fake))
    assert "hooksim_core.cli" in targets
    assert layer_of("hooksim_core.cli", layers) > layer_of(module_name(fake), layers)
