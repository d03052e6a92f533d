"""The package's layers, from its static import graph (every `import` and `from ... import` in the source, those
inside functions included, read with ast; not those under `if TYPE_CHECKING:`, which never run): no module imports
itself round a circle, and only the presentation layer imports the presentation layer. The presentation layer is the
CLI (hopper/cli), the benchmarks (hopper/bench), the charts (hopper/charts) and the design report (hopper/report.py,
which draws a Design with the charts); the models, the DEM, the crosscheck and the design below them take what they
show as arguments (a chart writer, a progress callback)."""
import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PRESENTATION = ("hopper.cli", "hopper.bench", "hopper.charts", "hopper.report")


def _module(path: Path) -> str:
    return ".".join(path.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__")


MODULES = {_module(p): p for p in (ROOT / "hopper").rglob("*.py")}


def _owner(name: str) -> str | None:
    """The package module that `name` (a module, or a name inside one) lives in."""
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _nodes(tree: ast.AST):
    """Every node of the tree but those under `if TYPE_CHECKING:` (imports for the type checker alone, never run: a
    function may name the type of an argument whose module imports it)."""
    for child in ast.iter_child_nodes(tree):
        if isinstance(child, ast.If) and ast.unparse(child.test) in ("TYPE_CHECKING", "typing.TYPE_CHECKING"):
            yield from (n for branch in child.orelse for n in (branch, *_nodes(branch)))
            continue
        yield child
        yield from _nodes(child)


def imports(module: str) -> set[str]:
    """The package modules `module` imports anywhere in its source when it runs."""
    path = MODULES[module]
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = set()
    for node in _nodes(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found |= {_owner(a.name) for a in node.names if a.name.split(".")[0] == "hopper"}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - node.level + 1]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module or ""
            if source.split(".")[0] == "hopper":  # `from hopper.x import y`: y a module of the package, or in x
                found |= {f"{source}.{a.name}" if f"{source}.{a.name}" in MODULES else _owner(source)
                          for a in node.names}
    return found - {module, None}


GRAPH = {m: imports(m) for m in MODULES}


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each a circle of imports."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while not component or component[-1] != v:
                component.append(stack.pop())
                on_stack.discard(component[-1])
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def _presentation(module: str) -> bool:
    return any(module == p or module.startswith(p + ".") for p in PRESENTATION)


def test_the_graph_sees_imports_inside_functions_and_of_submodules():
    """The reader itself: hopper.cli imports its command modules as names of a package (`from hopper.cli import
    app`), hopper.design the models inside its functions; both are edges, and a circle of three is found."""
    assert {"hopper.cli.app", "hopper.cli.dem"} <= GRAPH["hopper.cli"]
    assert {"hopper.stress.limits", "hopper.stress.walls", "hopper.outlet.design"} <= GRAPH["hopper.design"]
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert "hopper.dem.scene" not in GRAPH["hopper.dem.budget"]  # its Scene is a type hint (TYPE_CHECKING) only


def test_no_module_imports_itself_round_a_circle():
    assert _cycles(GRAPH) == []


def test_only_the_presentation_layer_imports_the_presentation_layer():
    upward = sorted(f"{m} -> {d}" for m, deps in GRAPH.items() if not _presentation(m)
                    for d in deps if _presentation(d))
    assert upward == [], "pass a writer or a callback in instead (module docstring)"
