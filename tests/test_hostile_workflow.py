"""Hostile and careless input, second sweep (issue 24), the workflow side;
one section per case, numbered as in the note of the issue:

1. a damping range that cannot identify alpha;
2. a result CSV edited by hand;
3. published values read only mid-run, outputs deleted before their replacement;
4. children of a killed Snakemake (the paper step), two builds in one folder;
5. SIGTERM at every stage;
6. benchmarks that rot (their quick modes);
7. tiny, equal and reversed ranges in the config's property test
   (tests/test_hostile_input.py).

The CLI and API cases of the issue are in tests/test_cli.py.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from workflow_helpers import SMOKE, copy_repository, refusal, snakemake

from fiberdt.study.config import ConfigError, check_study, validate_config

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def bare(tmp_path_factory) -> Path:
    """A copy of the repository without results, for dry runs."""
    return copy_repository(tmp_path_factory.mktemp("bare"))


def smoke_config(**doe) -> dict:
    config = yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())
    config["doe"].update(doe)
    return validate_config(config)


# ------------------------------------------- 1. alpha that cannot be identified

TINY_DAMPING = {"start": 1.0e-12, "stop": 2.0e-12, "levels": 5}


def _chain_doe(scheme: str, n: int, betas) -> pd.DataFrame:
    from fiberdt.physics.material import Material
    from fiberdt.study.eigen_doe import eigen_doe
    from fiberdt.symbolic.derivation import derived_maps

    return eigen_doe(derived_maps(scheme), Material(1e-3, 2500.0, 0.3), n, "full", [1e9, 5.5e9, 1e10], betas, hertz_velocity=100.0)


def test_a_damping_range_that_cannot_identify_alpha_is_refused_with_the_smallest_that_works(bare):
    """Before: ``doe.damping {start: 1e-12, stop: 2e-12, levels: 5}`` planned
    the smoke study, which fitted alpha = -3.09e10 (vv, N = 5) with a tight
    interval, exit 0. After: one line naming doe.damping, before any job,
    with the smallest range that works; that range is accepted and a tenth
    less is refused (the number is derived, not typed)."""
    line = refusal(bare, yaml.safe_dump({"doe": {"damping": TINY_DAMPING}}))
    assert "config key doe.damping" in line and "not identifiable" in line, line
    found = re.search(r"smallest range that works: start ([-+.e0-9]+), stop ([-+.e0-9]+) \((\d+) levels, (\w+)\)", line)
    assert found, line
    start, stop, count, spacing = float(found[1]), float(found[2]), int(found[3]), found[4]
    assert count == 5 and spacing == "linear"
    check_study(smoke_config(damping={"start": start, "stop": stop, "levels": count}))
    with pytest.raises(ConfigError, match=r"config key doe\.damping"):
        check_study(smoke_config(damping={"start": start, "stop": start + 0.9 * (stop - start), "levels": count}))


def test_one_beta_level_is_refused():
    with pytest.raises(ConfigError, match=r"config key doe\.damping: one level of beta"):
        check_study(smoke_config(damping={"start": 50.0, "stop": 50.0, "levels": 1}))


def test_a_fit_below_the_identifiable_level_is_marked_and_printed_as_such():
    """The fit on its own (no config check): the issue's design gives the
    5-sphere chain a constant dt_Guo/dt - 1 = -0.049 (its undamped step lies
    above dt_Guo), which the fit through the origin explains by a negative
    alpha with a tight interval. A damped step cannot exceed the undamped
    one, so a negative vv alpha is wrong: the row must say not identifiable,
    and no table, paper table, comparison or shipped alpha may show it."""
    from fiberdt.presentation.paper import NOT_IDENTIFIED_NOTE, not_identified_note
    from fiberdt.presentation.paper import alpha_table as paper_alpha_table
    from fiberdt.presentation.tables import ALPHA_FORMATS, alpha_cells, to_latex, to_markdown
    from fiberdt.study.reconciliation import reconciliation
    from fiberdt.study.regression import fit_doe
    from fiberdt.study.shipped_alpha import package_alpha_table

    tiny, _ = fit_doe(_chain_doe("vv", 5, np.linspace(1e-12, 2e-12, 5)), method="eigen", system="axial", damping_mass="full")
    wide, _ = fit_doe(_chain_doe("vv", 5, np.linspace(0.0, 200.0, 5)), method="eigen", system="axial", damping_mass="full")
    linear = tiny[tiny.fit == "linearized"]
    assert (linear.alpha < -1e9).all() and ((linear.ci_high - linear.ci_low) < 0.5 * linear.alpha.abs()).all()  # the symptom
    assert not tiny.identifiable.any() and (tiny.signal_to_noise < 1e-6).all()
    assert wide.identifiable.all() and (wide.alpha > 0).all() and (wide.signal_to_noise > 100).all()

    both = pd.concat([tiny.assign(n_particles=5), wide.assign(n_particles=500)], ignore_index=True)
    # no goodness of fit either for a fit whose alpha means nothing (the tables printed its R^2)
    cells = alpha_cells(both)
    fit_columns = ["se", "ci_low", "ci_high", "adj_r2", "adj_r2_centered", "worst_unsafe_residual"]
    assert cells.loc[~both.identifiable, fit_columns].isna().all().all()
    assert cells.loc[both.identifiable, fit_columns].notna().all().all()
    wrong = [f"{a:.4f}" for a in tiny.alpha]
    worst = [f"{r:+.2%}".replace("%", "\\%") for r in tiny.worst_unsafe_residual]
    for text in (
        to_latex(alpha_cells(both), ALPHA_FORMATS),
        to_markdown(alpha_cells(both), ALPHA_FORMATS),
        paper_alpha_table(both, "eigen", "full"),  # "n.i." (its caption says it: the 3D table fits the width)
    ):
        assert ("not identifiable" in text or " n.i. " in text) and not any(w in text for w in wrong), text
        assert not any(w in text for w in worst), text  # nor the worst residual of a fit that means nothing
        assert f"{float(wide.alpha.iloc[0]):.4f}" in text
    # the caption explains "n.i." exactly where its table prints it
    assert not_identified_note(both) == NOT_IDENTIFIED_NOTE and " n.i. " in paper_alpha_table(both, "eigen", "full")
    identified = wide.assign(n_particles=500)
    assert not_identified_note(identified) == "" and "n.i." not in paper_alpha_table(identified, "eigen", "full")
    published = pd.DataFrame(
        [
            {"method": "eigen", "scheme": "vv", "system": "chain", "n_particles": n, "alpha": 2.8, "adj_r2": 0.999, "damping_mass": "full"}
            for n in (5, 500)
        ]
    ).assign(reference_step="dt_guo", convention_source="stated")
    compared = reconciliation(published, both, ["full"], [])
    assert compared[compared.n_particles == 5].alpha_axial.isna().all()
    assert compared[compared.n_particles == 500].alpha_axial.notna().all()
    shipped = package_alpha_table(both, published.iloc[:0])
    assert list(shipped.n_particles) == [500]


# ------------------------------------------- 2. a result table edited by hand


def _double_dt_keeping_mtime(path: Path) -> None:
    stat = path.stat()
    frame = pd.read_csv(path)
    frame["dt_crit"] = 2 * frame["dt_crit"]
    frame.to_csv(path, index=False, lineterminator="\n")
    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))


def test_a_table_edited_by_hand_is_refused_by_its_reader(tmp_path):
    """Before: the same shape with dt_crit doubled (mtime kept) read back
    as if the workflow had written it. After: the reader names the file and
    how to make it again; the table as written still reads."""
    from fiberdt.study.atomic import write_csv
    from fiberdt.study.grid import TableError, read_table

    path = tmp_path / "results" / "eigen" / "vv_n5.csv"
    write_csv(path, _chain_doe("vv", 5, [0.0, 100.0, 200.0]))
    assert len(read_table(path, ["dt_crit"])) == 9
    _double_dt_keeping_mtime(path)
    with pytest.raises(TableError) as error:
        read_table(path, ["dt_crit"])
    message = str(error.value)
    assert str(path) in message and f"--forcerun {path}" in message and "\n" not in message, message


@pytest.mark.slow
@pytest.mark.liggghts
def test_a_doe_edited_by_hand_stops_the_fit_that_reads_it(smoke_copy):
    """The smoke study: a DOE table edited by hand, then the fits rerun:
    the fit job fails with the one line, naming the file, on Snakemake's
    console; the alpha table is not rewritten from it."""
    doe = smoke_copy / "results" / "eigen" / "full" / "vv_n5.csv"
    alpha = smoke_copy / "results" / "tables" / "alpha_eigen.csv"
    before = alpha.read_bytes()
    _double_dt_keeping_mtime(doe)
    result = snakemake(smoke_copy, *SMOKE, "--forcerun", "fit", check=False)
    output = result.stdout + result.stderr
    assert result.returncode != 0
    assert f"error: {doe.relative_to(smoke_copy)}: changed since the workflow wrote it" in output, output[-3000:]
    assert "--forcerun results/eigen/full/vv_n5.csv" in output
    assert not alpha.exists() or alpha.read_bytes() == before


# ------------------------------------------- 3. published values

HEADER = "method,scheme,system,n_particles,alpha,adj_r2,damping_mass,reference_step,convention_source\n"
ROW = 'liggghts,vv,"2 fibers",11,2.93,0.999,effective,sqrt_me_k,inferred\n'
PUBLISHED = [
    ("empty", "", "cannot read the table"),
    ("comments only", "# a citation\n", "cannot read the table"),
    ("broken quote", HEADER + 'liggghts,vv,"2 fibers,11,2.93,0.999,effective,sqrt_me_k,inferred\n', "cannot read the table"),
    ("missing column", HEADER.replace(",adj_r2", "") + ROW.replace(",0.999", ""), "missing columns adj_r2"),
    ("no rows", HEADER, "no rows"),
    ("text alpha", HEADER + ROW.replace("2.93", "abc"), "alpha 'abc' in row 1"),
    ("negative alpha", HEADER + ROW.replace("2.93", "-1"), "alpha"),
    ("unknown scheme", HEADER + ROW.replace("liggghts,vv", "liggghts,rk4"), "scheme 'rk4' in row 1 is not one of"),
    ("fractional N", HEADER + ROW.replace(",11,", ",11.5,"), "n_particles"),
    ("no LIGGGHTS value", HEADER + ROW.replace("liggghts,vv", "eigen,vv"), "has no liggghts row"),
]


@pytest.mark.parametrize(("content", "message"), [p[1:] for p in PUBLISHED], ids=[p[0] for p in PUBLISHED])
def test_published_values_are_checked_before_any_job(bare, content, message):
    """Before: an empty file or a broken quote ended in a pandas traceback in
    the published_comparison job. After: one line naming the key and the
    file, from ``snakemake -n``."""
    (bare / "config" / "pv_hostile.csv").write_text(content)
    line = refusal(bare, "published_values: config/pv_hostile.csv\n")
    assert "config key published_values" in line and "config/pv_hostile.csv" in line and message in line, line


@pytest.mark.slow
@pytest.mark.liggghts
def test_a_broken_published_values_file_keeps_the_earlier_comparison(smoke_copy):
    """Before: Snakemake deleted published_comparison.csv when the job
    started, then the job failed on the file. After: the run stops before
    any job, and every earlier table is as it was."""
    tables = {p: p.stat().st_mtime_ns for p in (smoke_copy / "results" / "tables").glob("*.csv")}
    assert smoke_copy / "results" / "tables" / "published_comparison.csv" in tables
    (smoke_copy / "config" / "published_values.csv").write_text(HEADER + 'eigen,euler,"chain,500,3.993,0.999,full,dt_guo,stated\n')
    result = snakemake(smoke_copy, *SMOKE, check=False)
    assert result.returncode != 0 and "config key published_values" in result.stdout + result.stderr
    assert {p: p.stat().st_mtime_ns for p in tables if p.exists()} == tables


# ------------------------------------------- 4. processes of a killed job

#: A job that runs a command with a grandchild (``sleep &`` under ``sh``), as
#: latexmk runs pdflatex: {run} starts it, then the job waits.
JOB = """\
import subprocess, sys, time
sys.path.insert(0, {src!r})
from fiberdt.workflow import tied
command = ["sh", "-c", "sleep 1000 & exec sleep 1001"]
{run}
"""
PLAIN = "subprocess.run(command)"
TIED = "tied.run(command)"


def _sleepers() -> list[str]:
    """The test's ``sleep 1000`` and ``sleep 1001`` themselves (not the
    supervisor or shell whose command line names them)."""
    return [p for p in _processes_under(Path("/")) if p.split(": ", 1)[1].startswith("sleep 100")]


def _wait_for(predicate, seconds: float, step: float = 0.1) -> bool:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(step)
    return predicate()


@pytest.mark.slow  # seconds of deliberate waiting
@pytest.mark.parametrize(("how", "run"), [("plain subprocess", PLAIN), ("tied", TIED)])
def test_a_killed_job_takes_its_grandchildren_with_it(tmp_path, how, run):
    """Before: build_paper.py ran latexmk with subprocess.run; killed, it
    left latexmk and pdflatex running (re-parented). The plain case shows
    that (and is cleaned up here); through fiberdt.workflow.tied the command
    and its children are gone within seconds of the job's SIGKILL."""
    script = tmp_path / "job.py"
    script.write_text(JOB.format(src=str(REPO / "src"), run=run))
    job = subprocess.Popen([sys.executable, str(script)])
    try:
        assert _wait_for(lambda: len(_sleepers()) == 2, 30), _sleepers()
        job.kill()
        job.wait()
        if how == "tied":
            assert _wait_for(lambda: not _sleepers(), 10), _sleepers()
        else:
            time.sleep(2)
            assert len(_sleepers()) == 2, "the control: a plain subprocess outlives its killed parent"
    finally:
        for line in _sleepers():
            os.kill(int(line.split(":")[0]), signal.SIGKILL)


def test_a_shell_rule_command_dies_with_snakemake_above_its_shell(tmp_path):
    """The notebook rules run papermill under ``bash -c``: the shell outlives
    a killed Snakemake, so the supervisor watches the shell's parent
    (``--watch $PPID``)."""
    command = f"{sys.executable} -m fiberdt.workflow.tied --watch $PPID -- sh -c 'sleep 1000 & exec sleep 1001'; echo done"
    controller = subprocess.Popen(
        [sys.executable, "-c", f"import subprocess, sys; subprocess.run(['bash', '-c', {command!r}])"],
        env=dict(os.environ, PYTHONPATH=str(REPO / "src")),
    )
    try:
        assert _wait_for(lambda: len(_sleepers()) == 2, 30), _sleepers()
        controller.kill()
        controller.wait()
        assert _wait_for(lambda: not _sleepers(), 10), _sleepers()
    finally:
        for line in _sleepers():
            os.kill(int(line.split(":")[0]), signal.SIGKILL)


HOLDER = """\
import sys, time
sys.path.insert(0, {src!r})
from fiberdt.workflow.tied import folder_lock
with folder_lock({folder!r}):
    open({marks!r}, "a").write(f"{{sys.argv[1]}} in {{time.monotonic()}}\\n")
    time.sleep(float(sys.argv[2]))
    open({marks!r}, "a").write(f"{{sys.argv[1]}} out {{time.monotonic()}}\\n")
"""


@pytest.mark.slow  # seconds of deliberate waiting
def test_one_build_at_a_time_per_folder(tmp_path):
    """Before: a quick rerun could put two latexmk in one build folder. After:
    the second build waits for the folder until the first is done, or killed."""
    marks = tmp_path / "marks.txt"
    script = tmp_path / "holder.py"
    script.write_text(HOLDER.format(src=str(REPO / "src"), folder=str(tmp_path / "build"), marks=str(marks)))
    first = subprocess.Popen([sys.executable, str(script), "first", "3"])
    assert _wait_for(lambda: marks.exists(), 30)
    second = subprocess.run([sys.executable, str(script), "second", "0"], timeout=120)
    first.wait(timeout=60)
    assert second.returncode == 0
    events = [line.split()[:2] for line in marks.read_text().splitlines()]
    assert events == [["first", "in"], ["first", "out"], ["second", "in"], ["second", "out"]], events
    # a holder killed mid-build releases the folder
    marks.unlink()
    killed = subprocess.Popen([sys.executable, str(script), "killed", "1000"])
    assert _wait_for(lambda: marks.exists(), 30)
    killed.kill()
    killed.wait()
    subprocess.run([sys.executable, str(script), "after", "0"], timeout=60, check=True)
    assert [line.split()[:2] for line in marks.read_text().splitlines()] == [["killed", "in"], ["after", "in"], ["after", "out"]]


@pytest.mark.slow
@pytest.mark.parametrize(("rule", "marker"), [("paper", "pdflatex"), ("notebook", "ipykernel")])
def test_kill_9_of_snakemake_in_the_paper_or_notebook_step_leaves_nothing_running(smoke_copy, rule, marker):
    """Before: kill -9 of Snakemake during the paper step left build_paper.py,
    latexmk and pdflatex running, and they wrote results/paper/paper.pdf
    after the controller died. After: nothing of the run is left within
    seconds and no paper is written after the kill."""
    paper = smoke_copy / "results" / "paper" / "paper.pdf"
    before = paper.stat().st_mtime_ns
    process = subprocess.Popen(
        [sys.executable, "-m", "snakemake", "--cores", "2", *SMOKE, "--forcerun", rule],
        cwd=smoke_copy,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        assert _wait_for(lambda: any(marker in p for p in _processes_under(smoke_copy)) or process.poll() is not None, 900, 0.05)
        assert process.poll() is None, f"snakemake ended before {marker} ran"
        process.kill()
        process.wait()
        assert _wait_for(lambda: not _processes_under(smoke_copy), 20), _processes_under(smoke_copy)
        time.sleep(2)
        # Snakemake removes a job's outputs when it starts it: the paper is
        # gone or the earlier one, never one written after the kill
        assert not paper.exists() or paper.stat().st_mtime_ns == before
    finally:
        if process.poll() is None:
            process.kill()


# ------------------------------------------- 5. SIGTERM


def _processes_under(path: Path) -> list[str]:
    """Processes whose command line or working directory lies under ``path``."""
    found = []
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit() or int(proc.name) == os.getpid():
            continue
        try:
            cmdline = (proc / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            cwd = os.readlink(proc / "cwd")
        except OSError:
            continue
        if str(path) in cmdline or cwd.startswith(str(path)):
            found.append(f"{proc.name}: {cmdline}")
    return found


LOCKED_SIGTERM = """\
import os, signal, sys, time
sys.path.insert(0, {src!r})


onstart:
    from fiberdt.workflow import signals

    if {install}:
        signals.install()
    select = workflow.scheduler._job_selector

    def selector(*args, **kwargs):
        # the scheduler holds its lock here (run_selector): the signal's
        # handler runs in this thread during the sleep
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(1.0)
        return select(*args, **kwargs)

    workflow.scheduler._job_selector = selector


rule all:
    input:
        expand("out/{{i}}.txt", i=range(4)),


rule one:
    output:
        "out/{{i}}.txt",
    shell:
        "sleep 1; touch {{output}}"
"""


@pytest.mark.workflow
@pytest.mark.parametrize("install", [True, False], ids=["fiberdt handler", "snakemake's own handler"])
def test_sigterm_while_the_scheduler_holds_its_lock(tmp_path, install):
    """The root cause of the run that only SIGKILL ended: Snakemake's SIGTERM
    handler takes the scheduler's lock, which the main thread holds while it
    selects jobs; the handler runs in that thread, so it waits for itself.
    A SIGTERM delivered exactly then: with Snakemake's handler the run is
    still there after 20 s (the control: if a Snakemake release fixes this,
    this case fails and fiberdt.workflow.signals can go); with the
    workflow's handler it is gone within seconds."""
    (tmp_path / "Snakefile").write_text(LOCKED_SIGTERM.format(src=str(REPO / "src"), install=install))
    process = subprocess.Popen([sys.executable, "-m", "snakemake", "-j2"], cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    try:
        if install:
            process.wait(timeout=60)
            assert process.returncode != 0
        else:
            with pytest.raises(subprocess.TimeoutExpired):
                process.wait(timeout=20)
    finally:
        if process.poll() is None:
            process.kill()
        process.wait()
    if install:
        output = process.stdout.read().decode()
        assert "Terminating processes on user request" in output, output
        assert not (tmp_path / ".snakemake" / "locks").exists() or not list((tmp_path / ".snakemake" / "locks").iterdir())


#: Per stage, the rule rerun and the text of a process of that stage's job.
STAGES = {
    "derivation": ("derive", ".derive.py"),
    "eigen DOE": ("eigen_doe", ".eigen_doe.py"),
    "3D DOE": ("fiber3d_doe", ".fiber3d_doe.py"),
    "LIGGGHTS shard": ("liggghts_shard", "fiberdt.liggghts.worker"),
    "fit": ("fit", ".fit.py"),
    "figure": ("fig_dt_vs_beta", ".figure.py"),
    "notebook": ("notebook", "papermill"),
    "paper": ("paper", "latexmk"),
}


@pytest.mark.slow
@pytest.mark.liggghts
@pytest.mark.parametrize("stage", list(STAGES))
def test_sigterm_at_every_stage_ends_the_run_within_seconds_and_it_resumes(smoke_copy, stage):
    """Before: SIGTERM to Snakemake alone waited for the running jobs, or
    deadlocked (above). After: at every stage, notebook and paper included,
    Snakemake and every process it started are gone within seconds, and a
    rerun finishes the study; a further dry run has nothing to do."""
    rule, marker = STAGES[stage]
    process = subprocess.Popen(
        [sys.executable, "-m", "snakemake", "--cores", "2", *SMOKE, "--forcerun", rule],
        cwd=smoke_copy,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 900
        while not any(marker in p for p in _processes_under(smoke_copy)):
            assert process.poll() is None, f"snakemake ended before a {stage} job ran"
            assert time.monotonic() < deadline, f"no {stage} job within 900 s"
            time.sleep(0.05)
        process.send_signal(signal.SIGTERM)
        started = time.monotonic()
        process.wait(timeout=60)
        gone = time.monotonic() - started
        deadline = time.monotonic() + 10
        while _processes_under(smoke_copy) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert not _processes_under(smoke_copy), _processes_under(smoke_copy)
        assert gone < 30, f"snakemake took {gone:.0f} s to end"
    finally:
        if process.poll() is None:
            process.kill()
    snakemake(smoke_copy, *SMOKE)
    again = snakemake(smoke_copy, *SMOKE, "-n")
    assert "Nothing to be done" in again.stdout + again.stderr
