"""Code inputs rerun only what changed: on the built smoke study, an edit
that cannot change a result plans no DOE job, and an edit of the stability
solver plans the eigen and 3D DOEs and what reads them."""

from __future__ import annotations

import pytest
from workflow_helpers import SMOKE, planned_jobs, snakemake

from fiberdt.study.config import load_study
from fiberdt.workflow.cluster import CLUSTER_RULES

pytestmark = [pytest.mark.slow, pytest.mark.liggghts]

#: The jobs that compute a design of experiments (minutes in the default
#: study): the rules that stay cluster jobs.
DOE_RULES = CLUSTER_RULES


def edit(path, old: str, new: str) -> None:
    text = path.read_text()
    assert text.count(old) == 1, (path, old)
    path.write_text(text.replace(old, new))


@pytest.mark.parametrize(
    ("path", "old", "new"),
    [
        ("src/fiberdt/_version.py", '__version__ = "0.2.0"', '__version__ = "0.2.1"'),
        (
            "src/fiberdt/workflow/logs.py",
            'format="%(asctime)s %(levelname)s %(name)s: %(message)s"',
            'format="%(asctime)s [%(levelname)s] %(name)s: %(message)s"',
        ),
        ("src/fiberdt/study/config.py", "shard per fiber (a shard runs", "shard per fiber (each shard runs"),
    ],
    ids=["version", "log format", "check message"],
)
def test_an_edit_that_cannot_change_a_result_reruns_no_doe(smoke_copy, path, old, new):
    before = snakemake(smoke_copy, *SMOKE, "-n")
    assert "Nothing to be done" in before.stdout + before.stderr
    edit(smoke_copy / path, old, new)
    jobs = set(planned_jobs(snakemake(smoke_copy, *SMOKE, "-n")))
    assert not jobs & DOE_RULES, jobs
    if "version" in path:
        # the version is recorded: provenance and what quotes it rerun, nothing else
        assert jobs <= {"provenance", "paper_inputs", "paper", "study"} and "provenance" in jobs, jobs
    else:
        assert jobs <= {"study"}, jobs


def test_an_edit_of_the_stability_solver_reruns_the_does_and_their_readers(smoke_copy):
    edit(
        smoke_copy / "src/fiberdt/physics/stability.py",
        "def modal_critical_time_step(maps: AmplificationMaps, chain: Chain) -> float:",
        "def modal_critical_time_step(maps: AmplificationMaps, chain: Chain) -> float:  # edited",
    )
    jobs = planned_jobs(snakemake(smoke_copy, *SMOKE, "-n"))
    # every eigen and 3D DOE and every sweep of the smoke study's plan
    study = load_study(smoke_copy / "config" / "smoke.yaml")
    assert jobs["eigen_doe"] == len(study.eigen_cases()) == 12
    assert jobs["fiber3d_doe"] == len(study.fiber3d_cases()) and jobs["fiber3d_sweep"] == len(study.sweep_files())
    assert {"eigen_solver_sample", "fit", "alpha_table", "fork_verdict", "paper"} <= set(jobs)
    assert {"fig_dt_vs_beta", "fig_alpha_vs_particles", "notebook"} <= set(jobs)
    # the symbolic stage does not use the solver
    assert "derive" not in jobs and "derive_chain_system" not in jobs
