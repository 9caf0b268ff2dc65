"""The package's structure: which module may import which."""

import ast
import os
import subprocess
import sys
from pathlib import Path

import swarm_abm

PACKAGE = Path(swarm_abm.__file__).parent


def _imports(path: Path) -> set[str]:
    """The swarm_abm modules a file imports, anywhere in it (a function's body too)."""
    module = "swarm_abm." + ".".join(path.relative_to(PACKAGE).with_suffix("").parts)
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parent = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                base = f"{parent}.{base}" if base else parent
            names = [f"{base}.{alias.name}" for alias in node.names] + [base]
        elif isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        else:
            continue
        found |= {n for n in names if n.startswith("swarm_abm")}
    return found


def test_no_module_of_the_package_imports_itself_through_others():
    files = {
        "swarm_abm." + ".".join(p.relative_to(PACKAGE).with_suffix("").parts): p
        for p in PACKAGE.rglob("*.py")
    }
    graph = {
        name.removesuffix(".__init__"): {
            i for i in _imports(path) if i in files or f"{i}.__init__" in files
        }
        - {name.removesuffix(".__init__")}
        for name, path in files.items()
    }
    # The package's __init__ re-exports its modules: importing it is importing them, so a
    # module importing the package is left out (it is what Python runs first anyway).
    for edges in graph.values():
        edges.discard("swarm_abm")
    state: dict[str, str] = {}

    def visit(node: str, path: list[str]) -> None:
        state[node] = "open"
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == "open":
                raise AssertionError("import circle: " + " -> ".join([*path, node, nxt]))
            if nxt not in state:
                visit(nxt, [*path, node])
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            visit(node, [])


def test_importing_a_module_of_the_package_reads_no_shipped_file_and_computes_nothing():
    # In a fresh interpreter: this one's tests have called the cached readers already.
    script = """
import importlib, pkgutil, swarm_abm
names = [m.name for m in pkgutil.walk_packages(swarm_abm.__path__, "swarm_abm.")
         if not m.name.endswith(("__main__", "dashboard.app"))]
modules = [importlib.import_module(name) for name in names]
for module in modules:
    for attribute, value in vars(module).items():
        cached = getattr(value, "cache_info", None)
        if cached is not None and getattr(value, "__module__", None) == module.__name__:
            assert cached().currsize == 0, f"importing ran {module.__name__}.{attribute}"
print(len(modules))
"""
    path = os.pathsep.join([str(PACKAGE.parent), os.environ.get("PYTHONPATH", "")])
    done = subprocess.run(
        [sys.executable, "-c", script],
        capture_output=True,
        text=True,
        timeout=600,
        env={**os.environ, "PYTHONPATH": path},
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert int(done.stdout) >= 25  # every module was imported
