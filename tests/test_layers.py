"""The package's layers, read from its own imports (module-level and function-local alike): no import
cycle anywhere, and each layer imports only from the layers below it. A failing test names the import."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "ctlrl"

# Lowest first; a module may import from its own layer and the ones before it. A module not listed
# fails the test: a new module is placed on purpose.
LAYERS = (
    ("base", ("errors", "schema", "stats", "paths", "arithmetic", "threads", "provenance")),
    ("numerical core", ("systems", "stl", "envs", "agents")),
    ("run identity", ("identity",)),
    ("algorithm declarations", ("algorithms",)),
    ("experiments and store", ("spec", "store")),
    ("run code", ("jobs",)),
    ("execution", ("worker", "executors", "ray_executor", "runner")),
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
    """A positive control: rollout.py imports its run code inside a function, and the graph holds the edge."""
    assert "ctlrl.jobs.train" in GRAPH["ctlrl.rollout"]


def test_the_spec_imports_no_run_code_and_no_torch():
    """Experiments load from the declarations alone (algorithms/): no ctlrl.jobs module, no torch."""
    code = "import sys, ctlrl.spec; print(sorted(m for m in sys.modules if m.startswith(('ctlrl.jobs', 'torch'))))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]", out


def test_every_declaration_names_run_code_that_exists():
    """Each algorithm's entry point is a Job class under ctlrl.jobs, built around its declaration."""
    from ctlrl.algorithms import ALGORITHMS
    from ctlrl.jobs import Job

    for name, algorithm in ALGORITHMS.items():
        job = algorithm.job()
        assert isinstance(job, Job) and job.algorithm is algorithm, name


def test_few_function_local_imports_each_saying_why():
    """Imports of ctlrl modules sit at the top of the module; the few inside a function (fewer than 10)
    say why on their line or the line above (torch or matplotlib kept out of the CLI's start, ...)."""
    local = []
    for module, path in MODULES.items():
        lines = path.read_text().splitlines()
        for fn in ast.walk(ast.parse(path.read_text())):
            if isinstance(fn, ast.FunctionDef | ast.AsyncFunctionDef):
                for node in ast.walk(fn):
                    if isinstance(node, ast.ImportFrom) and (node.level or (node.module or "").startswith("ctlrl")):
                        local.append((module, node.lineno, lines[node.lineno - 1], lines[node.lineno - 2]))
    assert len(local) < 10, [f"{m}:{n}" for m, n, _, _ in local]
    unexplained = [f"{m}:{n}" for m, n, line, above in local if "#" not in line and not above.strip().startswith("#")]
    # an import in a block of imports is explained by the comment on the block's first line
    blocks = {(m, n) for m, n, _, _ in local}
    unexplained = [u for u in unexplained if (u.split(":")[0], int(u.split(":")[1]) - 1) not in blocks]
    assert not unexplained, f"function-local imports without a reason: {unexplained}"


def test_the_commands_are_thin():
    """A command parses, calls the library and renders: no command body (after its docstring) over 40 lines,
    the options it declares aside."""
    long = []
    for path in sorted((PACKAGE / "cli").glob("*.py")):
        for fn in ast.parse(path.read_text()).body:
            commands = [d for d in getattr(fn, "decorator_list", []) if "command" in ast.unparse(d)]
            if isinstance(fn, ast.FunctionDef) and commands:
                body = fn.body[1:] if isinstance(fn.body[0], ast.Expr) else fn.body
                if body[-1].end_lineno - body[0].lineno + 1 > 40:
                    long.append(f"{path.name}:{fn.name}")
    assert not long, f"commands over 40 lines: {long}"
