"""The package's layers, read from its own imports (module-level and function-local alike): no import
cycle anywhere, and each layer imports only from the layers below it. A failing test names the import."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "ctlrl"

# Lowest first; a module may import from its own layer and the ones before it. A module not listed
# fails the test: a new module is placed on purpose.
LAYERS = (
    ("base", ("errors", "schema", "stats", "paths", "arithmetic", "threads", "provenance")),
    ("numerical core", ("systems", "stl", "envs", "agents")),
    ("learners", ("jobs", "identity")),
    ("experiments and store", ("spec", "store", "worker", "executors", "ray_executor", "runner")),
    ("results", ("results", "reference")),
    (
        "readers",
        (
            "claims",
            "figures",
            "report",
            "readme",
            "benchmarks",
            "plan",
            "checking",
            "compare",
            "watch",
            "frames",
            "rollout",
        ),
    ),
    ("command line", ("cli", "__main__")),
)


def _modules() -> dict[str, Path]:
    out = {}
    for path in PACKAGE.rglob("*.py"):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _imports(module: str) -> set[str]:
    """The ctlrl modules ``module`` imports (``from . import x`` names submodule x where there is one)."""
    path = MODULES[module]
    package = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = ".".join(package[: len(package) - node.level + 1]) if node.level else ""
            target = ".".join(p for p in (base, node.module or "") if p) if node.level else node.module
            targets = [f"{target}.{a.name}" if f"{target}.{a.name}" in MODULES else target for a in node.names]
        else:
            continue
        found |= {t for t in targets if t in MODULES and t != module}
    return found


GRAPH = {m: _imports(m) for m in MODULES}


def _layer(module: str) -> int:
    top = module.split(".")[1] if "." in module else "__init__"
    for i, (_, names) in enumerate(LAYERS):
        if top in names:
            return i
    if top == "__init__":
        return len(LAYERS)  # the package's own __init__ registers everything
    pytest.fail(f"ctlrl.{top} is in no layer of tests/test_layers.py: place it")


def test_no_module_imports_a_module_that_imports_it_back():
    index, low, stack, on, cycles = {}, {}, [], set(), []

    def visit(v):  # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in GRAPH[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    for v in sorted(GRAPH):
        if v not in index:
            visit(v)
    assert not cycles, f"import cycles: {cycles}"


def test_each_layer_imports_only_from_the_layers_below():
    upward = [
        f"{m} ({LAYERS[_layer(m)][0]}) imports {d} ({LAYERS[_layer(d)][0]})"
        for m in sorted(GRAPH)
        if m != "ctlrl"
        for d in sorted(GRAPH[m])
        if d != "ctlrl" and _layer(d) > _layer(m)
    ]
    assert not upward, "imports against the layers:\n" + "\n".join(upward)


def test_the_graph_sees_function_local_imports():
    """A positive control: jobs/train.py imports its learners inside a function, and the graph holds the edge."""
    assert "ctlrl.agents.loop" in GRAPH["ctlrl.jobs.train"]
