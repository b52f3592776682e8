"""The package's import graph, read from the source with :mod:`ast`.

The workflow uses it to derive each rule's code inputs (every module the
rule's script or notebook can import, transitively, function-level imports
included), so that editing a module reruns exactly the rules whose results
it can change. Nothing here imports the modules it reads.
"""

from __future__ import annotations

import ast
import functools
import json
from collections.abc import Iterable
from pathlib import Path

PACKAGE = "fiberdt"
#: Modules no rule's results can depend on, left out of every rule's code
#: inputs: they decide only what a rule's log says and where it goes (a log
#: is no result), so a new log format reruns nothing. Each imports nothing
#: of the package (a test holds it).
LOG_ONLY = frozenset({"fiberdt.workflow.logs"})
#: The module that loads LIGGGHTS, and the repository folder the library is
#: built from (src/liggghts: build script, patches, this project's styles).
#: A rule whose code can load the library has every file there as a code
#: input: a new bond style or patch is a new library (a new cache key of
#: src/liggghts/build.sh), so it reruns the LIGGGHTS rules and nothing else.
#: Conservative where Debian's library runs (it holds none of them).
LIBRARY_LOADER = "fiberdt.liggghts.capi"
LIBRARY_SOURCES = Path("src") / "liggghts"
PACKAGE_DIR = Path(__file__).resolve().parents[1]
SOURCE_ROOT = PACKAGE_DIR.parent


def module_file(module: str) -> Path | None:
    """The source file of ``module`` (a package's ``__init__.py``), or None."""
    base = SOURCE_ROOT.joinpath(*module.split("."))
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _is_package(module: str) -> bool:
    return (SOURCE_ROOT.joinpath(*module.split(".")) / "__init__.py").is_file()


def _resolve(module: str | None, level: int, importer: str) -> str | None:
    """The absolute name of ``from <level dots><module> import ...`` in ``importer``."""
    if level == 0:
        return module
    parts = importer.split(".")
    base = parts if _is_package(importer) else parts[:-1]
    base = base[: len(base) - (level - 1)]
    return ".".join([*base, module] if module else base)


def _is_type_checking(test: ast.expr) -> bool:
    """``if TYPE_CHECKING:`` or ``if typing.TYPE_CHECKING:``."""
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _runtime_nodes(tree: ast.AST):
    """Every node of ``tree`` except the bodies of ``if TYPE_CHECKING:``
    blocks: imports only a type checker runs change no result (grimp is
    asked to leave them out too)."""
    pending = [tree]
    while pending:
        node = pending.pop()
        yield node
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            pending.extend(node.orelse)
            continue
        pending.extend(ast.iter_child_nodes(node))


def imported_modules(source: str, importer: str | None = None) -> set[str]:
    """The package modules a piece of code imports at run time, at any depth
    of the code (``if TYPE_CHECKING:`` blocks left out).

    ``importer`` is the module the code belongs to (for relative imports);
    ``from pkg import name`` counts ``pkg.name`` when that is a module, else
    ``pkg`` (as grimp does).
    """
    found = set()
    for node in _runtime_nodes(ast.parse(source)):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level and importer is None:
                continue
            base = _resolve(node.module, node.level, importer or "")
            if base is None:
                continue
            # `from pkg import mod` imports the module pkg.mod (its parents run
            # too: module_closure adds them); `from mod import name`, mod
            names = [f"{base}.{a.name}" if module_file(f"{base}.{a.name}") else base for a in node.names]
        else:
            continue
        for name in names:
            if (name == PACKAGE or name.startswith(PACKAGE + ".")) and module_file(name) is not None:
                found.add(name)
    return found


def _with_parents(module: str) -> set[str]:
    """Importing ``a.b.c`` runs ``a/__init__`` and ``a/b/__init__`` too."""
    parts = module.split(".")
    return {".".join(parts[:k]) for k in range(1, len(parts) + 1)}


def module_closure(modules: Iterable[str]) -> set[str]:
    """Every package module the given ones import, transitively, themselves included."""
    pending = set().union(*(_with_parents(m) for m in modules)) if modules else set()
    seen: set[str] = set()
    while pending:
        module = pending.pop()
        if module in seen:
            continue
        seen.add(module)
        for imported in _direct_imports(module):
            pending |= _with_parents(imported) - seen
    return seen


@functools.cache
def _direct_imports(module: str) -> frozenset[str]:
    """The package modules one module imports (parsed once per process: the
    workflow asks for the closure of every rule's script at each start)."""
    path = module_file(module)
    return frozenset() if path is None else frozenset(imported_modules(path.read_text(), module))


def import_graph() -> dict[str, set[str]]:
    """Module -> package modules it imports directly, for every module of the package."""
    graph = {}
    for path in sorted(PACKAGE_DIR.rglob("*.py")):
        relative = path.relative_to(SOURCE_ROOT).with_suffix("")
        parts = relative.parts[:-1] if relative.name == "__init__" else relative.parts
        module = ".".join(parts)
        graph[module] = imported_modules(path.read_text(), module) - {module}
    return graph


def notebook_source(path: str | Path) -> str:
    """The code cells of a Jupyter notebook, joined."""
    cells = json.loads(Path(path).read_text())["cells"]
    return "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")


def code_inputs(path: str | Path, relative_to: str | Path | None = None) -> list[str]:
    """Source files a script or notebook depends on: its imports' closure
    (the :data:`LOG_ONLY` modules left out), and the LIGGGHTS library's
    sources (:data:`LIBRARY_SOURCES`) where that closure can load it.

    Returns
    -------
    list of str
        Paths relative to ``relative_to`` (default: the repository, the
        parent of ``src/``), sorted.
    """
    path = Path(path)
    source = notebook_source(path) if path.suffix == ".ipynb" else path.read_text()
    root = Path(relative_to) if relative_to is not None else SOURCE_ROOT.parent
    closure = module_closure(imported_modules(source) - LOG_ONLY)
    files = {module_file(m) for m in closure}
    if LIBRARY_LOADER in closure:
        files |= {f for f in (SOURCE_ROOT.parent / LIBRARY_SOURCES).rglob("*") if f.is_file()}
    return sorted(str(f.relative_to(root.resolve())) for f in files if f is not None)


def script_code(name: str, repository: str | Path | None = None) -> list[str]:
    """Library sources the rule script ``workflow/scripts/<name>.py`` imports,
    transitively: an edit of any of them reruns the rule, an edit elsewhere
    does not."""
    root = Path(repository) if repository is not None else SOURCE_ROOT.parent
    return code_inputs(root / "workflow" / "scripts" / f"{name}.py", root)
