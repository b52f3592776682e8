"""Wall time of the whole default study from scratch with ``snakemake -j2``.

Builds the default config in a scratch copy of this checkout and prints the
wall time (targets on two cores: under 6 minutes with the composite bond alone,
under 8 with the fork's bond added, as the default study runs) with the load average
before and after (the machine may be shared: CPU seconds bend less under
other load than wall time), the number of jobs, the rules that cost most
(Snakemake's ``benchmark:`` files: wall and CPU seconds), the CPU of
Snakemake's own process (scheduling between jobs), and the LIGGGHTS
DOE: runs, steps, CPU seconds (the shards' own, and what the worker
reports per run), us per step, and the bare-simulator limit: a sample
of the DOE's own runs (spread over every run of every bisection, each as
long as it was) run again in the worker after the study, with the study's
energy checks and as one chunk less a run of 1 step after contact (the
physics alone; ``benchmarks/liggghts.py``, ``doe_bare_step``), per step
times the DOE's steps. One case's bare cost does not stand for the DOE's
(the DOE's mix of geometries, speeds and contacts costs more per step).

    .venv/bin/python benchmarks/study.py [--quick] [--keep DIR] [--configfile FILE] [--baseline RESULTS]

``--baseline RESULTS`` compares each bond's DOE dt_crit with another build's
(``RESULTS/liggghts/<bond>/doe.csv``) point by point against the bisection tolerance.

``--quick`` builds a tiny LIGGGHTS-only study up to its DOE table: the same
code paths in seconds (``tests/test_benchmarks.py`` runs it).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))
sys.path.insert(0, str(REPO / "benchmarks"))

from workflow_helpers import copy_repository  # noqa: E402

from fiberdt.liggghts.capi import LIBRARY_VARIABLE, source_built_library  # noqa: E402

#: The quick study: LIGGGHTS alone, one convention, a 2 x 2 DOE of one geometry and velocity, short runs.
QUICK_STUDY = """\
damping_mass: full
doe:
  youngs_modulus: {start: 1.0e+9, stop: 2.0e+9, levels: 2}
  damping: {start: 0.0, stop: 50.0, levels: 2}
eigen: {enabled: false}
fiber3d: {enabled: false}
liggghts:
  bond: composite
  geometries: [head_on]
  spheres_per_fiber: 5
  velocities: [1.0]
  steps: 300
  shards: 1
  bisection: {blind_sample: 0}
  validation: {enabled: false}
  detector: {enabled: false}
"""


#: Runs Snakemake's command line in this process and, at exit, writes the
#: CPU seconds of this process alone (its threads, not its jobs) to the file
#: $FIBERDT_BENCH_OWN_CPU: what scheduling and bookkeeping cost.
OWN_CPU_VARIABLE = "FIBERDT_BENCH_OWN_CPU"
SNAKEMAKE_WITH_OWN_CPU = f"""\
import atexit, os, resource, runpy, sys
def own_cpu():
    usage = resource.getrusage(resource.RUSAGE_SELF)
    with open(os.environ["{OWN_CPU_VARIABLE}"], "w") as handle:
        handle.write(str(usage.ru_utime + usage.ru_stime))
atexit.register(own_cpu)
sys.argv = ["snakemake", *sys.argv[1:]]
runpy.run_module("snakemake", run_name="__main__")
"""


def load() -> str:
    return "load average {:.2f} {:.2f} {:.2f}".format(*os.getloadavg())


def rule_costs(workdir: Path) -> pd.DataFrame:
    """Seconds per rule (wall, CPU), summed over its jobs, from the benchmark files."""
    rows = []
    for path in (workdir / "results" / "benchmarks").rglob("*.tsv"):
        rule = path.relative_to(workdir / "results" / "benchmarks").parts[0].removesuffix(".tsv")
        table = pd.read_csv(path, sep="\t")
        rows.append({"rule": rule, "jobs": 1, "wall_s": table["s"].iloc[0], "cpu_s": table["cpu_time"].iloc[0]})
    frame = pd.DataFrame(rows)
    return frame.groupby("rule").sum().sort_values("wall_s", ascending=False)


def liggghts_doe(workdir: Path, costs: pd.DataFrame, config: Path, quick: bool) -> None:
    """Print each LIGGGHTS bond's DOE: runs, steps and CPU, and its
    bare-simulator limit, from a sample of the DOE's own runs
    (``benchmarks/liggghts.py``, :func:`doe_bare_step`); and the shards'
    CPU of all bonds together."""
    from liggghts import doe_bare_step

    total_steps = 0
    for path in sorted((workdir / "results" / "liggghts").glob("*/doe.csv")):
        doe = pd.read_csv(path)
        runs, steps, worker_cpu = int(doe.runs.sum()), int(doe.steps.sum()), float(doe.cpu_s.sum())
        total_steps += steps
        print(f"LIGGGHTS DOE, {path.parent.name} bond: {len(doe)} points, {runs} runs, {steps} steps ({steps / len(doe):.0f} per point)")
        print(f"  the worker's own CPU over every run: {worker_cpu:.3g} s, {1e6 * worker_cpu / steps:.2f} us per step")
        sampled = 4 if quick else BARE_SAMPLE
        as_run, bare = doe_bare_step(doe, path.parent.name, sampled, 1 if quick else 3, config)
        print(
            f"  {sampled} of its runs again (after the study, alone): {as_run:.2f} us per step as the worker ran them; "
            f"bare-simulator limit (the same runs as one chunk, physics only): {bare:.2f} us per step, "
            f"{bare * steps / 1e6:.1f} s CPU for the DOE's steps"
        )
    shards = costs.loc["liggghts_shard"] if "liggghts_shard" in costs.index else None
    if shards is not None and total_steps:
        print(
            f"  shards of every bond ({int(shards.jobs)} jobs): {shards.cpu_s:.1f} s CPU (Snakemake), {shards.wall_s:.1f} s wall summed; "
            f"{1e6 * shards.cpu_s / total_steps:.2f} us CPU per step"
        )


#: DOE runs measured again for the bare-simulator limit, spread over the DOE.
BARE_SAMPLE = 120


KEYS = ["damping_mass", "geometry", "youngs_modulus", "beta", "velocity"]


def against_baseline(workdir: Path, baseline: Path, tolerance: float) -> None:
    """Print each LIGGGHTS bond's DOE dt_crit against another build's
    (``baseline``: its results directory): how many points agree within the
    bisection tolerance, and every one that does not; and the shards' CPU
    of both."""
    for path in sorted((workdir / "results" / "liggghts").glob("*/doe.csv")):
        bond = path.parent.name
        old_path = baseline / "liggghts" / bond / "doe.csv"
        if not old_path.exists() and bond == "composite":
            old_path = baseline / "liggghts" / "doe.csv"  # the layout before the bonds
        if not old_path.exists():
            print(f"against {baseline}: no {bond} bond DOE there")
            continue
        doe, old = pd.read_csv(path), pd.read_csv(old_path)
        both = doe.merge(old, on=KEYS, suffixes=("", "_baseline"), validate="one_to_one")
        ratio = both.dt_crit / both.dt_crit_baseline - 1.0
        within = ratio.abs() <= tolerance
        print(f"against {baseline}, {bond} bond: {len(both)} common points of {len(doe)}; ", end="")
        print(f"dt_crit within the bisection tolerance ({tolerance:g}) at {int(within.sum())}")
        print(f"  identical at {int((ratio == 0).sum())}; relative difference {ratio.min():+.3%} to {ratio.max():+.3%}")
        for _, row in both[~within].iterrows():
            print(
                f"  {row.geometry} {row.damping_mass} E={row.youngs_modulus:.4g} beta={row.beta:.4g} v={row.velocity:g}: "
                f"{row.dt_crit / row.dt_crit_baseline - 1:+.3%} ({row.runs} runs; baseline {row.runs_baseline})"
            )
        print(f"  baseline: {int(old.runs.sum())} runs, {int(old.steps.sum())} steps, worker CPU {old.cpu_s.sum():.1f} s")
    shards = sorted((baseline / "benchmarks" / "liggghts_shard").rglob("*.tsv"))
    if shards:
        cpu = sum(pd.read_csv(path, sep="\t")["cpu_time"].iloc[0] for path in shards)
        print(f"  baseline shards of every bond: {cpu:.1f} s CPU (Snakemake)")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keep", type=Path, help="build in DIR and keep it")
    parser.add_argument("--configfile", help="a study file instead of the default")
    parser.add_argument("--quick", action="store_true", help="a tiny LIGGGHTS study up to its DOE table, in seconds")
    parser.add_argument("--baseline", type=Path, help="another build's results directory: compare the LIGGGHTS DOE with it")
    args = parser.parse_args(argv)
    base = args.keep or Path(tempfile.mkdtemp(prefix="fiberdt-study-bench-"))
    try:
        workdir = copy_repository(base / "study")
        extra = ["--configfile", str(Path(args.configfile).resolve())] if args.configfile else []
        targets = []
        if args.quick:
            (workdir / "quick.yaml").write_text(QUICK_STUDY)
            extra, targets = ["--configfile", "quick.yaml"], ["results/liggghts/composite/doe.csv"]
        before = load()
        started = time.perf_counter()
        # The scratch copy has no build cache: the fork bond runs through this
        # checkout's LIGGGHTS build (as make reproduce names it).
        env = dict(os.environ)
        if not env.get(LIBRARY_VARIABLE) and (built := source_built_library()) is not None:
            env[LIBRARY_VARIABLE] = built
        own_cpu = base / "snakemake-own-cpu"
        env[OWN_CPU_VARIABLE] = str(own_cpu)
        result = subprocess.run(
            [sys.executable, "-c", SNAKEMAKE_WITH_OWN_CPU, *targets, "-j2", *extra], cwd=workdir, capture_output=True, text=True, env=env
        )
        wall = time.perf_counter() - started
        if result.returncode != 0:
            sys.exit(f"the study failed:\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}")
        after = load()
        costs = rule_costs(workdir)
        what = "quick LIGGGHTS study up to its DOE" if args.quick else "default study" if not args.configfile else args.configfile
        print(
            f"{what} from scratch, snakemake -j2: {wall:.1f} s wall ({wall / 60:.2f} min; "
            "targets: under 6 min with the composite bond alone, under 8 with the fork's added, as the default study runs)"
        )
        print(f"  {before} before, {after} after (2 cores)")
        print(f"{int(costs.jobs.sum())} jobs; {costs.wall_s.sum():.1f} s of job wall time, {costs.cpu_s.sum():.1f} s of job CPU in all;")
        print(f"Snakemake's own process (scheduling, bookkeeping; its jobs not counted): {float(own_cpu.read_text()):.1f} s CPU")
        print("the costliest rules:")
        print(costs.head(12).to_string(float_format=lambda v: f"{v:.1f}"))
        if any((workdir / "results" / "liggghts").glob("*/doe.csv")):
            # the study file Snakemake read: the user's (from where they ran this), else the scratch copy's
            config = workdir / "config" / "config.yaml"
            if args.quick:
                config = workdir / "quick.yaml"
            elif args.configfile:
                config = Path(args.configfile).resolve()
            liggghts_doe(workdir, costs, config, args.quick)
            if args.baseline:
                from fiberdt.study.config import load_study

                against_baseline(workdir, args.baseline, load_study(config).liggghts.bisection.tolerance)
        return 0
    finally:
        if args.keep is None:
            shutil.rmtree(base, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
