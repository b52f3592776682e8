"""The code's structure: every rule lists the modules its code imports, the
package's imports form a tree, the numeric core stays light, ruff is clean."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import grimp
import pytest

from fiberdt.workflow.importgraph import LIBRARY_SOURCES, LOG_ONLY, import_graph, imported_modules, notebook_source, script_code

REPO = Path(__file__).resolve().parents[1]


def workflow_rules(workdir: Path, configfile: str = "config/smoke.yaml"):
    """(name, script or None, code inputs, is a shell rule) of every rule, as
    Snakemake parsed them."""
    from snakemake.api import SnakemakeApi
    from snakemake.settings.types import (
        ConfigSettings,
        DeploymentSettings,
        OutputSettings,
        ResourceSettings,
        StorageSettings,
        WorkflowSettings,
    )

    with SnakemakeApi(OutputSettings(quiet={"all"})) as api:
        workflow = api.workflow(
            resource_settings=ResourceSettings(cores=1),
            config_settings=ConfigSettings(configfiles=[workdir / configfile]),
            storage_settings=StorageSettings(),
            workflow_settings=WorkflowSettings(),
            deployment_settings=DeploymentSettings(),
            snakefile=workdir / "Snakefile",
            workdir=workdir,
        )
        rules = []
        for rule in workflow._workflow.rules:
            code = list(rule.input.get("code", []))
            script = (workdir / "workflow" / "rules" / rule.script).resolve() if rule.script else None
            rules.append((rule.name, script, code, rule.shellcmd is not None))
        return rules


def modules_loaded_by(source: str) -> set[str]:
    """The package modules that running the import statements of ``source``
    really loads (in a fresh interpreter)."""
    tree = ast.parse(source)
    imports = [ast.unparse(node) for node in ast.walk(tree) if isinstance(node, ast.Import | ast.ImportFrom)]
    program = "\n".join([*imports, "import sys, json", "print(json.dumps(sorted(m for m in sys.modules if m.startswith('fiberdt'))))"])
    out = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True, check=True, cwd=REPO).stdout
    return set(json.loads(out.splitlines()[-1]))


def module_path(module: str) -> str:
    base = Path("src", *module.split("."))
    return str(base / "__init__.py") if (REPO / base).is_dir() else str(base.with_suffix(".py"))


def unlisted_modules(source: str, code: list[str]) -> set[str]:
    """Source files that running the imports of ``source`` loads but ``code``
    (a rule's code inputs) does not list; the :data:`LOG_ONLY` modules, and
    packages loaded only for them, are left out of code inputs by design."""
    loaded = modules_loaded_by(source)
    others = loaded - LOG_ONLY
    exempt = set(LOG_ONLY) | {m for m in loaded - LOG_ONLY if any(x.startswith(m + ".") for x in LOG_ONLY)}
    exempt -= {m for m in exempt if any(o.startswith(m + ".") for o in others - exempt)}
    return {module_path(m) for m in loaded - exempt} - set(code)


def rule_sources() -> list[tuple[str, str, list[str]]]:
    """(rule, source of its code, its code inputs) of every rule that runs package code."""
    rules = []
    for name, script, code, _is_shell in workflow_rules(REPO):
        if script is not None:
            rules.append((name, script.read_text(), code))
        elif name == "notebook":
            rules.append((name, notebook_source(REPO / "notebooks" / "compare_methods.ipynb"), code))
        else:
            assert not code, name
    return rules


@pytest.mark.workflow
def test_every_rule_lists_the_modules_its_code_imports():
    """Loaded modules come from running the imports, not from the import
    graph the workflow uses: a rule missing a module it runs fails here."""
    rules = rule_sources()
    assert len(rules) >= 15
    checked = {}
    for name, source, code in rules:
        key = (source, tuple(code))  # the figure rules share one script and one list
        if key not in checked:
            checked[key] = unlisted_modules(source, code)
        assert not checked[key], f"rule {name} runs {sorted(checked[key])} but does not list it as input"


@pytest.mark.workflow
def test_a_rule_missing_a_module_is_caught():
    """The check above can fail: the eigen DOE's own module dropped from its
    list is reported, and nothing else is."""
    _name, source, code = next(r for r in rule_sources() if r[0] == "eigen_doe")
    dropped = "src/fiberdt/study/eigen_doe.py"
    assert dropped in code
    assert unlisted_modules(source, [c for c in code if c != dropped]) == {dropped}


def test_log_only_modules_import_nothing_of_the_package():
    """What LOG_ONLY leaves out of code inputs could otherwise hide a dependency."""
    graph = import_graph()
    for module in LOG_ONLY:
        assert graph[module] == set(), module


#: The layers of the package, bottom first: a module may import its own
#: layer and those below it, never one above.
LAYERS = (
    ("fiberdt", "fiberdt._version", "fiberdt.files"),
    ("fiberdt.physics",),
    ("fiberdt.symbolic",),
    ("fiberdt.study",),
    ("fiberdt.liggghts",),
    ("fiberdt.presentation",),
    ("fiberdt.cli", "fiberdt.__main__", "fiberdt.workflow"),
)


#: Layer entries that are modules, not packages (no submodules).
MODULE_ENTRIES = {"fiberdt", "fiberdt._version", "fiberdt.files", "fiberdt.__main__"}
TOP = len(LAYERS) - 1


def layer_of(module: str) -> int:
    """Index in :data:`LAYERS` of the entry naming ``module`` (a package entry holds its submodules)."""
    for index, entries in enumerate(LAYERS):
        for entry in entries:
            if module == entry or (entry not in MODULE_ENTRIES and module.startswith(entry + ".")):
                return index
    raise AssertionError(f"{module} belongs to no layer")


def upward_imports(graph: dict[str, set[str]]) -> list[tuple[str, str]]:
    """(importer, imported) of every import from a lower layer into a higher one."""
    return sorted((m, i) for m, imported in graph.items() for i in imported if layer_of(i) > layer_of(m))


def test_every_layer_imports_only_downwards():
    """physics imports nothing above it, symbolic only physics, study not
    LIGGGHTS nor presentation, and so on (grimp reads every import, at any
    depth of the code)."""
    graph = grimp_graph()
    assert {layer_of(m) for m in graph} == set(range(len(LAYERS)))
    assert upward_imports(graph) == []


def test_an_upward_import_is_caught():
    graph = {"fiberdt.physics.fiber3d": {"fiberdt.liggghts.deck"}, "fiberdt.study.plan": {"fiberdt.physics.material"}}
    assert upward_imports(graph) == [("fiberdt.physics.fiber3d", "fiberdt.liggghts.deck")]


def test_the_command_imports_only_the_physics():
    """``fiberdt`` stays light: every module it can load is physics (and the
    strict file reader), and it loads no pandas, matplotlib, statsmodels,
    sympy or jsonschema."""
    from fiberdt.workflow.importgraph import module_closure

    closure = module_closure({"fiberdt.cli"})
    assert {layer_of(m) for m in closure} <= {0, 1, TOP}
    command = {"fiberdt.cli", *(f"fiberdt.cli.{m}" for m in ("main", "script", "evaluator", "plot"))}
    assert {m for m in closure if layer_of(m) == TOP} <= command
    heavy = ("pandas", "matplotlib", "statsmodels", "sympy", "jsonschema")
    program = f"import fiberdt.cli, sys; print(sorted(m for m in {heavy!r} if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    cycles, state, stack = [], {}, []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == "open":
                cycles.append([*stack[stack.index(nxt) :], nxt])
            elif nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            visit(node)
    return cycles


def grimp_graph() -> dict[str, set[str]]:
    graph = grimp.build_graph("fiberdt", exclude_type_checking_imports=True)
    return {m: set(graph.find_modules_directly_imported_by(m)) for m in graph.modules}


def test_the_package_imports_form_no_cycle():
    assert _cycles(grimp_graph()) == []


def test_the_cycle_check_finds_a_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == [["a", "b", "c", "a"]]


def test_our_import_graph_equals_grimps():
    """The workflow's code inputs come from importgraph; grimp is the oracle
    (every import at any depth, package-relative ones resolved): the two
    graphs are the same, module for module."""
    assert import_graph() == grimp_graph()


def test_imports_only_a_type_checker_runs_are_no_code_inputs():
    """An edit of a module imported under ``if TYPE_CHECKING:`` changes no
    result of the importer: it is no code input (the else branch runs)."""
    source = (
        "from typing import TYPE_CHECKING\n"
        "import typing\n"
        "if TYPE_CHECKING:\n    from fiberdt.study.plan import Study\n"
        "if typing.TYPE_CHECKING:\n    import fiberdt.study.paths\n"
        "else:\n    import fiberdt.study.counts\n"
        "def f():\n    from fiberdt.physics import limits\n"
    )
    assert imported_modules(source) == {"fiberdt.study.counts", "fiberdt.physics.limits"}


def test_the_rules_that_load_liggghts_have_its_sources_as_code_inputs():
    """An edit of a bond style, patch or the build script (a new library)
    reruns the rules whose scripts can load LIGGGHTS, and no other: the
    shard has every tracked file of src/liggghts among its code inputs, the
    eigenvalue DOE none."""
    tracked = subprocess.run(["git", "ls-files", str(LIBRARY_SOURCES)], cwd=REPO, capture_output=True, text=True, check=True).stdout.split()
    assert any(f.endswith(".cpp") for f in tracked) and any(f.endswith(".patch") for f in tracked)
    for rule in ("liggghts_shard", "liggghts_validation"):
        assert set(tracked) <= set(script_code(rule)), rule
    assert not any(f.startswith(str(LIBRARY_SOURCES)) for f in script_code("eigen_doe"))


@pytest.mark.parametrize(
    "module",
    [
        "fiberdt.physics.stability",
        "fiberdt.physics.timestep",
        "fiberdt.study.eigen_doe",
        "fiberdt.study.config",
        "fiberdt.study.plan",
        "fiberdt.physics.amplification",
        "fiberdt.cli",
        "fiberdt",
    ],
)
def test_the_numeric_core_needs_no_sympy_snakemake_or_liggghts(module):
    program = (
        f"import {module}, sys\n"
        "maps = open('/proc/self/maps').read()\n"
        "print(sorted(m for m in ('sympy', 'snakemake') if m in sys.modules), 'liggghts' in maps)"
    )
    out = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[] False"


def test_ruff_is_clean():
    """ruff check (which includes RUF100: every noqa names a rule ruff checks) and format."""
    result = subprocess.run([sys.executable, "-m", "ruff", "check", "."], cwd=REPO, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    fmt = subprocess.run(
        [sys.executable, "-m", "ruff", "format", "--check", "src", "tests", "benchmarks", "workflow/scripts"],
        cwd=REPO,
        capture_output=True,
        text=True,
    )
    assert fmt.returncode == 0, fmt.stdout + fmt.stderr


def test_the_repository_cites_only_its_own_documents():
    """The briefs the project was written from are not part of it: every
    definition is in docs/, and nothing points at the briefs."""
    listing = subprocess.run(["git", "ls-files"], cwd=REPO, capture_output=True, text=True, check=True).stdout.split()
    briefs = ("SPEC" + ".md", "LIGGGHTS" + ".md")  # split, so that this file does not cite them
    citing = [name for name in listing if (REPO / name).is_file() and any(b in (REPO / name).read_text(errors="ignore") for b in briefs)]
    assert not citing, citing


def test_every_public_function_and_class_has_a_docstring():
    import ast

    missing = []
    for path in sorted((REPO / "src" / "fiberdt").rglob("*.py")):
        for node in ast.parse(path.read_text()).body:
            members = [node]
            if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                members += [n for n in node.body if isinstance(n, ast.FunctionDef)]
            for member in members:
                public = isinstance(member, ast.FunctionDef | ast.ClassDef) and not member.name.startswith("_")
                if public and ast.get_docstring(member) is None:
                    missing.append(f"{path.relative_to(REPO)}:{member.lineno} {member.name}")
    assert not missing, missing
