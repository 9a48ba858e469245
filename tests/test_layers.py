"""The project's layers, read from the source (ast; imports inside functions count too).

- postproc/ is YADE-free: it never imports yade_scripts/ or yade, of materials/ only the
  parameter files' paths (materials.params, itself importing nothing of the project), and never
  starts yade (a subprocess call naming it);
- yade_scripts/ and materials/ import of postproc only its base (postproc/base/);
- inside postproc each layer imports only its own and those below it:
  base -> analysis (postproc's top-level modules) -> studies/ -> figures/ -> report (and the
  study command, postproc/study.py) -> bench/ (the benchmarks, which time all of it);
- production code (postproc/, yade_scripts/, materials/) never imports tests/
  (neither as `tests.x` nor as a bare module of tests/ put on sys.path);
- no import cycle among the project's modules, tests/ included.
"""
import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("postproc", "yade_scripts", "materials")
PRODUCTION = PACKAGES
TESTS = "tests"
YADE_MODULES = ("yade", "minieigen", "minieigenHP")
# calls that start a process: a first argument naming yade there starts it
PROCESS_CALLS = {"run", "Popen", "call", "check_call", "check_output", "system", "execv", "execvp", "spawnv"}


def discover(root=ROOT):
    """{module name: path}: the packages' modules by dotted name, tests/ modules by bare and dotted name."""
    modules = {}
    for package in PACKAGES:
        for path in sorted((root / package).rglob("*.py")):
            name = ".".join(path.relative_to(root).with_suffix("").parts)
            modules[name.removesuffix(".__init__")] = path
    for path in sorted((root / TESTS).glob("*.py")):
        modules[path.stem] = path                    # pytest's rootdir puts tests/ on sys.path
        modules[f"{TESTS}.{path.stem}"] = path
    return modules


def owner(path, root=ROOT):
    """The top folder of a file: postproc, yade_scripts, materials or tests."""
    return path.relative_to(root).parts[0]


def canonical(path, root=ROOT):
    """One name per file (a tests/ module is tests.<name>)."""
    name = ".".join(path.relative_to(root).with_suffix("").parts)
    return name.removesuffix(".__init__")


def imported_names(path, module):
    """(line, dotted name) of every import in a file, at any depth, relative ones resolved.

    `from a import b` gives a.b (a module or a name in a); importlib.import_module("x") gives x.
    """
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(parts + ([base] if base else []))
            for alias in node.names:
                yield node.lineno, f"{base}.{alias.name}" if base else alias.name
        elif (isinstance(node, ast.Call) and node.args
              and getattr(node.func, "attr", getattr(node.func, "id", None)) == "import_module"
              and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str)):
            yield node.lineno, node.args[0].value


def resolve(name, modules):
    """The project module an imported name lands in (longest known prefix), or None."""
    while name:
        if name in modules:
            return name
        name = name.rpartition(".")[0]
    return None


def import_edges(root=ROOT):
    """[(file, line, importing module, imported module)] over the project, canonical names."""
    modules = discover(root)
    edges = []
    for name, path in modules.items():
        if name != canonical(path, root):
            continue                                 # a tests/ module under its bare name: read it once
        for line, imported in imported_names(path, name):
            target = resolve(imported, modules)
            if target is not None:
                target = canonical(modules[target], root)
                if target != name:
                    edges.append((path, line, name, target))
    return edges


def where(path, line):
    return f"{path.relative_to(ROOT)}:{line}"


def strongly_connected(graph):
    """Tarjan's strongly connected components with more than one module (iterative)."""
    index, low, on_stack, stack, found, counter = {}, {}, set(), [], [], 0
    for start in graph:
        if start in index:
            continue
        work = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = counter
        counter += 1
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph.get(child, ())))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
    return found


# the one module of materials/ that postproc may import: the parameter files' paths (base.paths)
PARAMS = "materials.params"
POSTPROC_LAYERS = ("base", "analysis", "studies", "figures", "report", "bench")


def postproc_layer(module):
    """The layer of a postproc module (POSTPROC_LAYERS), None outside postproc."""
    parts = module.split(".")
    if parts[0] != "postproc":
        return None
    if module in ("postproc.report", "postproc.study"):     # the report and the study command on top
        return "report"
    if len(parts) >= 2 and parts[1] in ("base", "studies", "figures", "bench"):
        return parts[1]
    return "analysis"


def test_postproc_never_imports_the_yade_side_nor_yade():
    modules = discover()
    bad = []
    for name, path in modules.items():
        if owner(path) != "postproc":
            continue
        for line, imported in imported_names(path, name):
            target = resolve(imported, modules)
            top = imported.split(".")[0]
            if ((target and owner(modules[target]) == "yade_scripts") or top in YADE_MODULES
                    or (target and owner(modules[target]) == "materials" and target != PARAMS)):
                bad.append(f"{where(path, line)} imports {imported}")
    assert not bad, "postproc/ must stay YADE-free:\n" + "\n".join(bad)


def test_the_parameter_paths_module_imports_nothing_of_the_project_nor_yade():
    """postproc.base.paths re-exports materials.params' file paths: params must then stay a leaf."""
    path = discover()[PARAMS]
    bad = [f"{where(path, line)} imports {name}" for line, name in imported_names(path, PARAMS)
           if name.split(".")[0] in PACKAGES + (TESTS,) + YADE_MODULES]
    assert not bad, f"{PARAMS} must import nothing of the project:\n" + "\n".join(bad)


def test_the_yade_side_imports_only_the_base_of_postproc():
    bad = [f"{where(path, line)} imports {target}" for path, line, _, target in import_edges()
           if owner(path) in ("yade_scripts", "materials") and postproc_layer(target) not in (None, "base")]
    assert not bad, "yade_scripts/ and materials/ may import only postproc.base:\n" + "\n".join(bad)


def test_postproc_layers_import_only_downward():
    rank = {layer: i for i, layer in enumerate(POSTPROC_LAYERS)}
    bad = [f"{where(path, line)}: {source} ({postproc_layer(source)}) imports {target} ({postproc_layer(target)})"
           for path, line, source, target in import_edges()
           if postproc_layer(source) and postproc_layer(target)
           and rank[postproc_layer(target)] > rank[postproc_layer(source)]]
    assert not bad, ("inside postproc the order is " + " -> ".join(POSTPROC_LAYERS) + ":\n" + "\n".join(bad))


def test_the_layer_of_a_module():
    assert [postproc_layer(m) for m in ("postproc.base.paths", "postproc.runs", "postproc.studies.onset",
                                        "postproc.figures.all", "postproc.report", "yade_scripts.lib.sweeps")] \
        == ["base", "analysis", "studies", "figures", "report", None]


def test_postproc_never_starts_yade():
    bad = []
    for path in sorted((ROOT / "postproc").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Call) and getattr(node.func, "attr", None) in PROCESS_CALLS and node.args:
                first = node.args[0]
                command = next(iter(getattr(first, "elts", [first])))   # the program of a list, or a shell line
                if isinstance(command, ast.Constant) and str(command.value).startswith("yade"):
                    bad.append(f"{where(path, node.lineno)} starts {command.value!r}")
    assert not bad, "postproc/ must not start yade:\n" + "\n".join(bad)


def test_production_code_never_imports_tests():
    bad = [f"{where(path, line)} ({source}) imports {target}" for path, line, source, target in import_edges()
           if owner(path) in PRODUCTION and target.split(".")[0] == TESTS]
    assert not bad, "production code must not import tests/ (fixtures live in tests/):\n" + "\n".join(bad)


def test_no_import_cycle():
    graph = {}
    for _, _, source, target in import_edges():
        graph.setdefault(source, set()).add(target)
        graph.setdefault(target, set())
    cycles = strongly_connected(graph)
    assert not cycles, "import cycles (function-level imports counted):\n" + "\n".join(
        " <-> ".join(c) for c in cycles)


def test_the_cycle_finder_finds_a_cycle_and_only_cycles():
    """The checker itself: a three-module ring and a self-contained chain."""
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}, "e": set()}
    assert strongly_connected(graph) == [["a", "b", "c"]]
    assert strongly_connected({"a": {"b"}, "b": set()}) == []


def test_imports_inside_functions_and_relative_ones_are_seen(tmp_path):
    (tmp_path / "postproc").mkdir()
    (tmp_path / "postproc" / "__init__.py").write_text("")
    (tmp_path / "postproc" / "a.py").write_text("def f():\n    from . import b\n    import materials.params\n")
    found = [name for _, name in imported_names(tmp_path / "postproc" / "a.py", "postproc.a")]
    assert found == ["postproc.b", "materials.params"]
