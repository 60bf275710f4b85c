"""The package root is lazy, each layer imports alone, and module-level imports point down the layers."""

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

import chacra

SOURCE = Path(__file__).resolve().parent.parent / "src" / "chacra"
HEAVY = ("numpy", "scipy", "shapely", "pydantic", "matplotlib", "starlette", "uvicorn", "threadpoolctl")

#: The layers from the bottom up (README, "How it is built"); a module may import its own layer or those below.
LAYERS = [
    {"errors", "tolerances", "hardware", "wording", "threads", "limits", "options"},
    {"geometry"},
    {"model", "formats"},
    {"kinematics", "examples"},
    {"analysis", "synthesis"},
    {"fabrication", "render"},
    {"app"},
    {"cli", "server"},
]
#: Imports allowed inside one layer (the others in a layer do not import each other).
WITHIN_A_LAYER = {("formats", "model"), ("synthesis", "analysis"), ("limits", "errors"), ("limits", "tolerances"),
                   ("options", "errors"), ("options", "hardware"), ("options", "limits")}


def loaded_after(statement: str) -> tuple[list[str], list[str]]:
    """The chacra modules and the heavy libraries (top-level names) loaded by ``statement`` in a fresh Python."""
    code = (f"{statement}; import sys; print(sorted(m for m in sys.modules if m.startswith('chacra'))); "
            f"print(sorted({{m.split('.')[0] for m in sys.modules if m.startswith({HEAVY!r})}}))")
    environment = dict(os.environ, PYTHONPATH=os.pathsep.join([str(SOURCE.parent), os.environ.get("PYTHONPATH", "")]))
    output = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                            env=environment).stdout.splitlines()
    return ast.literal_eval(output[0]), ast.literal_eval(output[1])


def test_import_chacra_loads_only_the_errors():
    assert loaded_after("import chacra") == (["chacra", "chacra.errors"], [])


def test_import_chacra_geometry_loads_the_geometry_alone():
    modules, heavy = loaded_after("import chacra.geometry")
    assert heavy == ["numpy", "shapely"]  # the polygon checks are shapely's
    assert {m.split(".")[1] for m in modules if "." in m} == {"errors", "geometry", "tolerances"}


def test_the_formats_leave_out_the_solver_and_the_pictures():
    modules, heavy = loaded_after("import chacra.formats")
    assert {"numpy", "pydantic", "shapely"} <= set(heavy) and {"scipy", "matplotlib"}.isdisjoint(heavy)
    assert {m.split(".")[1] for m in modules if "." in m} == {"errors", "formats", "geometry", "hardware", "limits",
                                                               "model", "tolerances"}


def test_the_command_line_starts_without_the_libraries():
    assert loaded_after("import chacra.cli.main")[1] == []


def test_every_public_name_resolves():
    for name in chacra.__all__:
        assert getattr(chacra, name) is not None, name
    assert set(chacra._LAZY) <= set(chacra.__all__) and set(chacra._LAZY) <= set(dir(chacra))
    assert chacra.Character.__module__ == "chacra.model.character"
    with pytest.raises(AttributeError, match="no attribute 'nonsense'"):
        chacra.nonsense  # noqa: B018


def test_the_solving_calls_run_single_threaded():
    from chacra.analysis import verify
    from chacra.app.design import design
    from chacra.kinematics import simulate

    for public, inner in ((chacra.simulate, simulate), (chacra.verify, verify), (chacra.design, design)):
        assert public.__wrapped__ is inner
    assert chacra.simulate is chacra.simulate  # wrapped once, then kept


def module_imports(path: Path) -> set[str]:
    """The chacra packages that a module imports at its top level (imports inside functions are made on use)."""
    names = set()
    for node in ast.parse(path.read_text(encoding="utf-8")).body:
        if isinstance(node, ast.Import):
            names |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            names.add(node.module)
    return {name.split(".")[1] for name in names if name.startswith("chacra.")}


def test_imports_point_down_the_layers():
    rank = {package: level for level, packages in enumerate(LAYERS) for package in packages}
    upward = []
    for path in sorted(SOURCE.rglob("*.py")):
        parts = path.relative_to(SOURCE).with_suffix("").parts
        if len(parts) == 1 and parts[0] in ("__init__", "__main__"):
            continue  # the root and ``python -m chacra`` stand above every layer
        package = parts[0]
        for target in sorted(module_imports(path) | {package}):
            if target not in rank:
                upward.append(f"chacra.{target} is in no layer: add it to LAYERS in tests/test_imports.py")
        for target in module_imports(path) - {package}:
            if rank.get(target, -1) > rank.get(package, -1) or (
                    rank.get(target) == rank.get(package) and (package, target) not in WITHIN_A_LAYER):
                upward.append(f"{path.relative_to(SOURCE)} imports chacra.{target}")
    assert sorted(set(upward)) == []
