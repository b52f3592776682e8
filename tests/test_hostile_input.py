"""Hostile and careless input: every hole a tester found, one test each,
numbered as in the issue that listed them.

1. jobs run the code of the tree being run, never a planted copy;
2. no config value reaches a shell command unquoted;
3. non-finite and meaningless numbers are refused;
4. sizes beyond what the solvers can do are refused, wildcards included;
5. duplicate keys, YAML aliases and huge config files are refused;
6. infrastructure failures are errors, not physics;
7. corrupt result tables fail the rule that reads them;
8. processes die with Snakemake, scratch space and permissions behave;
9. the command line validates every option (see also test_cli.py).

Refusals are checked on ``snakemake -n``: the one line naming the key comes
before any job runs. The CLI cases are in-process.
"""

from __future__ import annotations

import json
import math
import os
import re
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis_jsonschema import from_schema
from hypothesis_profiles import examples
from workflow_helpers import SMOKE, copy_repository, snakemake
from workflow_helpers import refusal as plan_refusal

from fiberdt.study.atomic import checksum_path, write_csv
from fiberdt.study.config import ConfigError, check_study, load_schema, reject_non_finite, validate_config
from fiberdt.study.grid import TableError, check_grid, read_table
from fiberdt.study.plan import Study
from fiberdt.study.scratch import scratch_directory

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def bare(tmp_path_factory) -> Path:
    """A copy of the repository without results, for dry runs."""
    return copy_repository(tmp_path_factory.mktemp("bare"))


def refusal(workdir: Path, text: str, *targets: str) -> str:
    """A plan refused in one line within 30 s (:func:`workflow_helpers.refusal`)."""
    return plan_refusal(workdir, text, *targets, limit=30.0)


# ------------------------------------------------------ 1. whose code runs


@pytest.mark.workflow
def test_jobs_run_this_trees_code_and_never_a_planted_copy(tmp_path):
    """Before: SRC pointed at <parent of repo>/src, and a planted
    ``raise SystemExit("hijacked")`` there stopped ``snakemake -n``; jobs ran
    the venv's copy. After: a changed module in the copy shows in a job."""
    workdir = copy_repository(tmp_path / "repo")
    planted = tmp_path / "src" / "fiberdt"
    planted.mkdir(parents=True)
    (planted / "__init__.py").write_text('raise SystemExit("hijacked")\n')
    marker = workdir / "imported-from.txt"
    init = workdir / "src" / "fiberdt" / "__init__.py"
    init.write_text(init.read_text() + f"\nopen({str(marker)!r}, 'a').write(__file__ + '\\n')\n")
    result = snakemake(workdir, "results/derivation/euler.json", *SMOKE)
    assert "hijacked" not in result.stdout + result.stderr
    assert (workdir / "results" / "derivation" / "euler.json").exists()
    imported = set(marker.read_text().split())
    assert imported == {str(init)}, imported


# ------------------------------------------------------ 2. shell injection


def test_every_shell_command_quotes_its_placeholders():
    """Every ``{...}`` of a ``shell:`` string is ``:q``-quoted, and none is a
    config value: papermill gets its parameters from a file."""
    shells = []
    for path in sorted((REPO / "workflow" / "rules").glob("*.smk")):
        text = path.read_text()
        for block in re.findall(r"\n    shell:\n((?:        .*\n)+)", text):
            shells.append((path.name, block))
    assert shells
    for name, block in shells:
        fields = re.findall(r"\{([^{}]*)\}", block)
        assert fields, (name, block)
        for field in fields:
            assert field.endswith(":q"), f"{name}: {{{field}}} is not quoted"
            assert re.split(r"[.:]", field)[0] in ("input", "output", "log", "params"), f"{name}: {field}"
            assert "config" not in field


@pytest.mark.slow
@pytest.mark.parametrize("name", ["o'brien.csv", "pv'$(touch advpwn)'.csv", "with space.csv"])
def test_published_values_path_with_shell_characters(smoke_copy, name):
    """Before: ``config/pv'$(touch advpwn)'.csv`` created ``advpwn`` and a
    plain apostrophe broke the notebook rule. After: the notebooks and the
    comparison run with the file, whatever its name."""
    (smoke_copy / "config" / name).write_bytes((smoke_copy / "config" / "published_values.csv").read_bytes())
    study = smoke_copy / "config" / "hostile.yaml"
    study.write_text(yaml.safe_dump({"published_values": f"config/{name}"}))
    result = snakemake(smoke_copy, "results/notebooks/compare_full_n20.html", *SMOKE, "config/hostile.yaml")
    assert not list(smoke_copy.rglob("advpwn")) and not (Path.cwd() / "advpwn").exists()
    # the comparison read the renamed file, and the notebook that shows it ran
    for rule in ("published_comparison", "notebook", "notebook_html"):
        assert f"rule {rule}:" in result.stdout + result.stderr, rule


def test_published_values_path_with_a_newline_is_refused(bare):
    line = refusal(bare, yaml.safe_dump({"published_values": "config/pub\nlished.csv"}))
    assert "published_values" in line and "control character" in line


# ------------------------------------------------------ 3. non-finite numbers

NON_FINITE = [
    ("liggghts: {ke_tolerance: .nan}", "liggghts.ke_tolerance"),
    ("liggghts: {bisection: {tolerance: .nan}}", "liggghts.bisection.tolerance"),
    ("fit: {confidence: .nan}", "fit.confidence"),
    ("material: {radius: .inf}", "material.radius"),
    ("doe: {youngs_modulus: {start: .nan, stop: 1.0e+10}}", "doe.youngs_modulus.start"),
    ("doe: {youngs_modulus: {start: 1.0e+9, stop: 1.0e+300}}", "doe.youngs_modulus.stop"),
    ("liggghts: {velocities: [.inf]}", "liggghts.velocities[0]"),
    ("liggghts: {velocities: [-.inf]}", "liggghts.velocities[0]"),
    ("doe: {damping: {start: 0.0, stop: 0.0, levels: 1}}", "doe.damping"),
    ("liggghts: {bisection: {tolerance: 1.0}}", "liggghts.bisection.tolerance"),
    ("published_values: ../outside.csv", "published_values"),
    ("published_values: /etc/passwd", "published_values"),
    ("published_values: config/missing.csv", "published_values"),
    ("fork_examples: ../outside.csv", "fork_examples"),
    ("fork_examples: config/published_values.csv", "fork_examples"),
    ("liggghts: {timeout: .inf}", "liggghts.timeout"),
]


@pytest.mark.parametrize(("text", "key"), NON_FINITE)
def test_non_finite_and_meaningless_values_are_refused(bare, text, key):
    """Before: NaN passed every bound (``ke_tolerance: .nan`` made every run
    stable, dt_crit 357-715x the prediction; ``tolerance: .nan`` gave alpha
    4.30 with exit 0), and ``radius: .inf`` failed after results were
    rewritten. After: one line naming the key, before any job."""
    line = refusal(bare, text + "\n")
    assert f"config key {key}" in line, line


# ------------------------------------------------------ 4. size limits

SIZES = [
    ("eigen: {particles: [1000000000]}", "eigen.particles[0]"),
    ("doe: {damping: {start: 0.0, stop: 1.0, levels: 1000000}}", "doe.damping.levels"),
    ("eigen: {particles: [3000], solver: dense}", "eigen.particles[0]"),
    ("liggghts: {shards: 1000}", "liggghts.shards"),
    ("fiber3d: {particles: [100000], schemes: [euler]}", "fiber3d.particles[0]"),
]


@pytest.mark.parametrize(("text", "key"), SIZES)
def test_sizes_beyond_the_solvers_are_refused_with_the_limit(bare, text, key):
    """Before: ``particles: [1000000000]`` took 23.8 GB and was OOM-killed,
    ``levels: 1000000`` took 4.2 GB. After: one line with the limit."""
    line = refusal(bare, text + "\n")
    assert f"config key {key}" in line, line
    assert re.search(r"limit|maximum|more than|at most|expected at most|shards for", line), line


WILDCARDS = [
    "results/eigen/full/vv_n1.csv",
    "results/eigen/full/vv_n7.csv",
    "results/eigen/half/vv_n5.csv",
    "results/fits/liggghts/full/euler_n3.csv",
    "results/fits/eigen/nonsense/full.csv",
    "results/fits/liggghts/head_on/half.csv",
    "results/fiber3d/guo/full/vv_n7.csv",
]


@pytest.mark.parametrize("target", WILDCARDS)
def test_targets_outside_the_study_are_refused(bare, target):
    """Before: a target on the command line skipped validation and wrote a
    mislabelled file. After: Snakemake finds no job for it, names it, and
    writes nothing."""
    result = snakemake(bare, "-n", target, *SMOKE, check=False)
    output = result.stdout + result.stderr
    assert result.returncode != 0, output
    assert target in output or "the study has no" in output, output
    assert not (bare / target).exists()


# ------------------------------------------------------ 5. strict YAML


def _laughs(levels: int = 9) -> str:
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, levels + 1)]
    return "\n".join(lines) + "\n"


STRICT = [
    ("material:\n  radius: 1.0e-3\n  radius: 2.0e-3\n", "duplicate key 'radius'"),
    ("base: &b {radius: 1.0e-3}\nmaterial: *b\n", "anchors and aliases are not allowed"),
    (_laughs(), "anchors and aliases are not allowed"),
    ("fit: {confidence: 0.9}\n# " + "x" * 2_000_000 + "\n", "more than the limit"),
]


@pytest.mark.parametrize(("text", "message"), STRICT, ids=["duplicate", "alias", "billion-laughs", "huge"])
def test_config_files_are_read_strictly(bare, text, message):
    """Before: a duplicate key silently kept the last value, a 9-level
    billion-laughs file hung at 2 GB. After: one line naming the file."""
    line = refusal(bare, text)
    assert message in line and "hostile.yaml" in line, line


def test_broken_yaml_stops_snakemake_before_the_workflow(bare):
    """Snakemake parses a ``--configfile`` itself, before the workflow's code
    runs: a file that is not YAML gets Snakemake's own one-line error."""
    (bare / "config" / "hostile.yaml").write_text("doe: [unclosed\n")
    result = snakemake(bare, "-n", *SMOKE, "config/hostile.yaml", check=False)
    output = result.stdout + result.stderr
    assert result.returncode != 0 and "Traceback" not in output
    assert "Config file is not valid JSON or YAML" in output, output


# ------------------------------------------------------ 6. verdicts


@pytest.mark.slow
@pytest.mark.liggghts
def test_a_worker_timeout_fails_the_job_instead_of_giving_zero(bare):
    """Before: ``timeout: 1.0e-4`` gave dt_crit = 0 with exit 0. After: the
    job fails with the timeout in its log, and no DOE table is written."""
    study = bare / "config" / "hostile.yaml"
    study.write_text("eigen: {enabled: false}\nfiber3d: {enabled: false}\nliggghts: {timeout: 1.0e-4, shards: 1}\n")
    result = snakemake(bare, "results/liggghts/composite/shards/full/shard0of1.csv", *SMOKE, "config/hostile.yaml", check=False)
    assert result.returncode != 0
    log = (bare / "results/logs/liggghts_shard/composite/full/shard0of1.log").read_text()
    assert "timed out after 0.0001 s" in log and "ended in timeout" in log, log[-2000:]
    assert not (bare / "results/liggghts/composite/shards/full/shard0of1.csv").exists()


def test_an_unloadable_library_reports_the_loaders_message(monkeypatch, tmp_path):
    """Before: "worker did not start: exit status None" plus the install
    hint, the loader's message lost. After: the loader's message, no hint."""
    from fiberdt.liggghts.capi import LiggghtsUnavailable, load_library

    broken = tmp_path / "libliggghts.so.3"
    broken.write_bytes(b"not an ELF file")
    monkeypatch.setattr("fiberdt.liggghts.capi.LIBRARY_NAMES", (str(broken),))
    monkeypatch.delenv("FIBERDT_LIGGGHTS_LIBRARY", raising=False)
    with pytest.raises(LiggghtsUnavailable) as error:
        load_library()
    assert str(broken) in str(error.value) and ("invalid ELF header" in str(error.value) or "too short" in str(error.value))
    assert "apt-get" not in str(error.value)


@pytest.mark.liggghts
def test_a_quick_crash_is_not_reported_as_a_timeout(tmp_path):
    """Before: crashes that took 0.4 s were "timed out after 600 s" (a race
    in ``Worker.run``). After: LIGGGHTS aborting on a bad command is an
    ``error`` with its message, seconds after the request."""
    from fiberdt.liggghts.deck import Case, run_request
    from fiberdt.liggghts.worker import Worker
    from fiberdt.physics.fiber import Fiber
    from fiberdt.physics.material import Material

    case = Case("head_on", Fiber(Material(1e-3, 2500.0, 0.3), 1e9, 0.0, "full", 5), 1.0)
    request = run_request(case, 1e-8, 100, chunk=10, ke_tolerance=1e-6)
    request["commands"] = [*request["commands"], "fix broken all no_such_fix_style"]
    with Worker(tmp_path / "w", timeout=600.0) as worker:
        result = worker.run(request)
    assert result.verdict == "error" and "ERROR" in result.reason, result
    assert "timed out" not in result.reason and result.wall_s < 30, result


# ------------------------------------------------------ 7. corrupt tables


def _cut_in_half(path: Path) -> None:
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[: 1 + (len(lines) - 1) // 2]))


#: A table cut in half, and what its reader says: with the checksum the
#: workflow wrote beside it (a table edited after the fact), and without one
#: (a table not written by the workflow: the row count catches it).
CORRUPT = [
    ("results/eigen/full/vv_n5.csv", "deleted", "results/eigen/full/vv_n5.csv (axial, full): 7 rows, the config asks for 15"),
    ("results/liggghts/composite/doe.csv", "deleted", "rows, the config asks for"),
    ("results/liggghts/composite/shards/full/shard0of2.csv", "deleted", "the shards of"),
    ("results/liggghts/composite/shards/full/shard0of2.csv", "kept", "changed since the workflow wrote it"),
]


@pytest.mark.slow
@pytest.mark.liggghts
@pytest.mark.parametrize(("table", "checksum", "message"), CORRUPT)
def test_a_table_cut_in_half_fails_the_rule_that_reads_it(smoke_copy, table, checksum, message):
    """Before: a results CSV cut in half fitted alpha on 7 of 15 points, and
    half of ``doe.csv`` gave 15 points instead of 30, with exit 0. After:
    the first rule that reads it fails (whichever Snakemake starts first),
    one ``error:`` line naming the file and what is wrong."""
    _cut_in_half(smoke_copy / table)
    if checksum == "deleted":
        checksum_path(smoke_copy / table).unlink()
    result = snakemake(smoke_copy, *SMOKE, check=False)
    assert result.returncode != 0
    errors = [
        line
        for log in (smoke_copy / "results" / "logs").rglob("*.log")
        for line in log.read_text().splitlines()
        if line.startswith("error: ")
    ]
    assert any(message in line for line in errors), errors or result.stderr[-3000:]


def test_check_grid_refuses_lost_doubled_and_foreign_rows(tmp_path):
    import pandas as pd

    grid = {"youngs_modulus": [1e9, 2e9], "beta": [0.0, 1.0, 2.0]}
    full = pd.DataFrame([{"youngs_modulus": e, "beta": b, "dt_crit": 1e-6} for e in grid["youngs_modulus"] for b in grid["beta"]])
    check_grid(full, "t.csv", grid)
    doubled = pd.concat([full.iloc[:-1], full.iloc[:1]])
    foreign = full.assign(beta=full.beta.replace(2.0, 3.0))
    for frame, message in [
        (full.iloc[:-1], "5 rows, the config asks for 6"),
        (doubled, "appears twice"),
        (foreign, "beta = 3 is not a level"),
        (full.assign(dt_crit=math.nan), "dt_crit is missing"),
    ]:
        with pytest.raises(TableError, match=re.escape(message)):
            check_grid(frame, "t.csv", grid)
    (tmp_path / "empty.csv").write_text("")
    with pytest.raises(TableError, match=r"empty\.csv: cannot read"):
        read_table(tmp_path / "empty.csv")
    write_csv(tmp_path / "t.csv", full)
    with pytest.raises(TableError, match="no column geometry"):
        read_table(tmp_path / "t.csv", ["geometry"])


# ------------------------------------------------------ 8. processes and disk


def _processes_under(path: Path) -> list[str]:
    found = []
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            cmdline = (proc / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            cwd = os.readlink(proc / "cwd")
        except OSError:
            continue
        if str(path) in cmdline or cwd.startswith(str(path)):
            found.append(f"{proc.name}: {cmdline}")
    return found


LONG_LIGGGHTS = """\
eigen: {enabled: false}
fiber3d: {enabled: false}
liggghts: {shards: 2, steps: 200000, validation: {enabled: false}, detector: {enabled: false}}
"""


@pytest.mark.slow
@pytest.mark.liggghts
@pytest.mark.parametrize("how", ["kill -9 of snakemake", "SIGTERM to the process group"])
def test_no_process_outlives_snakemake(tmp_path, how):
    """Before: after kill -9 the shard script and the LIGGGHTS worker ran on
    as orphans, and SIGTERM to the group hung Snakemake (once > 76 s).
    After: within seconds nothing of the run is left."""
    workdir = copy_repository(tmp_path / "repo")
    (workdir / "config" / "hostile.yaml").write_text(LONG_LIGGGHTS)
    env = dict(os.environ, TMPDIR=str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    process = subprocess.Popen(
        [sys.executable, "-m", "snakemake", "--cores", "2", *SMOKE, "config/hostile.yaml"],
        cwd=workdir,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + 120
        while not any("fiberdt.liggghts.worker" in p for p in _processes_under(tmp_path)):
            assert process.poll() is None and time.monotonic() < deadline, "no LIGGGHTS worker started"
            time.sleep(0.2)
        if how.startswith("kill"):
            process.kill()
        else:
            os.killpg(process.pid, signal.SIGTERM)
        process.wait(timeout=60)
        deadline = time.monotonic() + 20
        while _processes_under(tmp_path) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert not _processes_under(tmp_path), _processes_under(tmp_path)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)


def test_scratch_space_of_a_killed_job_is_emptied_at_its_next_start(tmp_path):
    """Before: killed jobs left 14 worker folders (546 MB) behind. After:
    scratch lives under the job's tmpdir, keyed by its output, and the next
    start of the same job removes what a killed one left."""
    owner = tmp_path / "results" / "shard0of2.csv"
    with scratch_directory(tmp_path / "tmp", owner) as killed:
        (killed / "leftover.dat").write_bytes(b"x" * 1000)
        # the job is killed here: its context never exits; the same job starts again
        with scratch_directory(tmp_path / "tmp", owner) as again:
            assert again == killed and not list(again.iterdir())
    assert not killed.exists() and killed.parent == tmp_path / "tmp"


@pytest.mark.parametrize(("umask", "mode"), [(0o022, 0o644), (0o002, 0o664), (0o077, 0o600)])
def test_results_respect_the_umask(tmp_path, umask, mode):
    """Before: ``mkstemp`` left every result 0600. After: 0666 minus the umask."""
    import pandas as pd

    old = os.umask(umask)
    try:
        write_csv(tmp_path / "t.csv", pd.DataFrame({"a": [1]}))
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "t.csv").stat().st_mode) == mode


# ------------------------------------------------------ 9. the command line

CLI = [
    (["--beta", "nan"], "--beta"),
    (["--beta", "inf", "--scheme", "vv_paper"], "--beta"),
    (["--youngs", "1e308"], "--youngs"),
    (["--youngs=-5e9"], "--youngs"),
    (["--spheres", "2.5"], "--spheres"),
    (["--spheres", "1"], "--spheres"),
]


@pytest.mark.parametrize(("args", "option"), CLI)
def test_command_line_refuses_with_the_option(capsys, args, option):
    """Before: ``--beta nan`` printed "inf s" with exit 0; ``--beta inf``
    broke vv_paper; 1e308 printed 0 s then a traceback; -5e9 gave "math
    domain error". After: exit 2, one line naming the option."""
    from fiberdt.cli import main

    base = {"--youngs": "1e9", "--radius": "1e-3", "--density": "2500", "--beta": "1"}
    given_options = {a.split("=")[0] for a in args if a.startswith("--")}
    argv = ["timestep", *args]
    for key, value in base.items():
        if key not in given_options:
            argv += [key, value]
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and option in err[0] and "Traceback" not in err[0], err


@pytest.mark.parametrize("spheres", ["1000000", "1e9"])
def test_huge_fibers_answer_fast(capsys, spheres):
    """Before: ``--particles 1e9`` was an allocation error and a dense
    N = 3000 ran for minutes. After: the structured solver or the
    infinite-fiber bound answers in well under the issue's 2 s."""
    from fiberdt.cli import main

    started = time.monotonic()
    main(["timestep", "--youngs", "1e9", "--radius", "1e-3", "--density", "2500", "--beta", "1", "--spheres", spheres, "--json"])
    elapsed = time.monotonic() - started
    step = json.loads(capsys.readouterr().out)["result"]
    assert elapsed < 10  # generous: a loaded CI machine; benchmarks/fiber3d.py prints the real figure
    assert 0 < step["dt_exact"] <= 2 * step["dt_guo"]


# ------------------------------------------------------ property test

NUMERIC_SPOILERS = st.sampled_from([math.nan, math.inf, -math.inf, 1e300, -1e300, 0.0, -1.0, 10**12])


def _spoil(config, data):
    """Replace one number somewhere in ``config`` (hypothesis picks which)."""
    leaves = []

    def walk(node, path):
        if isinstance(node, dict):
            for key, value in node.items():
                walk(value, (*path, key))
        elif isinstance(node, list):
            for index, value in enumerate(node):
                walk(value, (*path, index))
        elif isinstance(node, (int, float)) and not isinstance(node, bool):
            leaves.append(path)

    walk(config, ())
    if not leaves:
        return config
    path = data.draw(st.sampled_from(leaves))
    node = config
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = data.draw(NUMERIC_SPOILERS)
    return config


def _check_in_process(config: dict, root: Path) -> None:
    """What the Snakefile runs before any job, minus Snakemake itself."""
    reject_non_finite(config)
    check_study(validate_config(config), root=root)


#: Where a drawn range starts, per factor (within the schema and the limits).
RANGE_STARTS = {"youngs_modulus": [1.0e9, 5.0e9, 1.0e12], "damping": [0.0, 1.0e-12, 1.0e-3, 1.0, 50.0]}


def _spoil_range(config, data, kind):
    """Replace one DOE range by a tiny, equal or reversed one (issue 24):
    from_schema draws start and stop independently, so these come rarely."""
    name = data.draw(st.sampled_from(sorted(RANGE_STARTS)))
    start = data.draw(st.sampled_from(RANGE_STARTS[name]))
    if kind == "tiny":
        width = data.draw(st.sampled_from([1e-15, 1e-12, 1e-10, 1e-6]))
        stop = start * (1.0 + width) if start else width
    elif kind == "equal":
        stop = start
    else:
        stop = start / 2.0 if start else -1.0
    spec = {"start": start, "stop": stop, "levels": data.draw(st.sampled_from([1, 2, 5, 15]))}
    spec["spacing"] = data.draw(st.sampled_from(["linear", "log"]))
    config.setdefault("doe", {})[name] = spec
    return config


def _accepted_study_fits_alpha(study) -> None:
    """What an accepted study promises its fits: every point of its design a
    row of its own in the result tables, and a positive alpha (a damped step
    is below the undamped one) that its design identifies, on the velocity
    Verlet chain of its shortest fiber."""
    import itertools

    import pandas as pd

    from fiberdt.physics.amplification import packaged_maps
    from fiberdt.study.design import spread_indices
    from fiberdt.study.eigen_doe import eigen_doe
    from fiberdt.study.regression import fit_doe

    grid = study.doe_grid("eigen")
    check_grid(
        pd.DataFrame([{"youngs_modulus": e, "beta": b, "dt_crit": 1.0} for e, b in itertools.product(*grid.values())]), "drawn", grid
    )
    counts = [*study.eigen.particles, *study.fiber3d.particles, *study.fiber3d.sweep, study.liggghts.spheres]
    finite = [int(n) for n in counts if math.isfinite(n)]
    betas = [study.betas[i] for i in spread_indices(50, len(study.betas))]
    doe = eigen_doe(
        packaged_maps("vv"),
        study.material,
        min(finite or [1000]),
        "full",
        study.youngs_moduli[:1],
        betas,
        hertz_velocity=study.hertz_velocity,
    )
    table, _ = fit_doe(doe, method="eigen", system="axial", damping_mass="full")
    assert (table.alpha > 0).all(), table[["reference_step", "fit", "alpha"]]
    assert table.identifiable.all(), table[["reference_step", "fit", "alpha", "signal_to_noise"]]


STRATEGY_SETTINGS = settings(
    max_examples=examples(150), deadline=None, database=None, derandomize=True, suppress_health_check=list(HealthCheck)
)


@STRATEGY_SETTINGS
@given(
    config=from_schema(load_schema()),
    data=st.data(),
    spoil=st.booleans(),
    range_kind=st.sampled_from(["drawn", "tiny", "equal", "reversed"]),
)
def test_any_config_is_refused_with_a_key_or_accepted(config, data, spoil, range_kind):
    """Configs drawn from the schema, some with one number spoiled, some with
    a tiny, equal or reversed DOE range: the checks either pass, and the
    study's design can be tabulated and identifies alpha, or raise one line
    naming a config key; nothing else (no overflow, no traceback from deeper
    down). Before issue 24's fixes a tiny damping range was accepted and
    fitted a negative alpha, and an equal range of E with 3 levels was
    accepted and failed mid-run (a design point twice)."""
    if range_kind != "drawn":
        config = _spoil_range(config, data, range_kind)
    if spoil:
        config = _spoil(config, data)
    try:
        _check_in_process(config, REPO)
    except ConfigError as error:
        text = str(error)
        assert "\n" not in text and text.startswith("config key"), text
        return
    _accepted_study_fits_alpha(Study(config))


@pytest.mark.slow
@settings(max_examples=8, deadline=None, database=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(config=from_schema(load_schema()), data=st.data(), spoil=st.booleans())
def test_snakemake_plans_or_refuses_any_config(bare_for_property, config, data, spoil):
    """The same on ``snakemake -n``: a study Snakemake plans, or one
    ``error:`` line naming a key before any job."""
    if spoil:
        config = _spoil(config, data)
    study = bare_for_property / "config" / "drawn.yaml"
    study.write_text(yaml.safe_dump(config))
    result = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--cores", "2", "--configfile", "config/drawn.yaml"],
        cwd=bare_for_property,
        capture_output=True,
        text=True,
        timeout=120,
    )
    output = result.stdout + result.stderr
    try:
        _check_in_process(yaml.safe_load(study.read_text()), bare_for_property)
        expected_ok = True
    except ConfigError:
        expected_ok = False
    if expected_ok:
        assert result.returncode == 0, output[-3000:]
    else:
        errors = [line for line in output.splitlines() if line.startswith("error:")]
        assert result.returncode != 0 and len(errors) == 1 and "config key" in errors[0], output[-3000:]
        assert "Traceback" not in output


@pytest.fixture(scope="module")
def bare_for_property(tmp_path_factory) -> Path:
    return copy_repository(tmp_path_factory.mktemp("property"))
