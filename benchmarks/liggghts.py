"""Benchmark of the LIGGGHTS runs and bisections of the study.

Prints, in one run, with the load average (``os.getloadavg``, 2 cores)
beside each section: CPU times are user + system seconds of the processes
that did the work (LIGGGHTS' own loop time, a wall time, is printed beside
the bare run only), so they bend less under other load than wall times.

1. ``run``: one run of the DOE's case (crosswise, E = 1 GPa, beta = 50, full
   damping mass, 1 m/s, at 0.99 x the predicted step, ``--steps`` after
   contact): ms per run and us per step in the long-lived ctypes worker (the
   study's check schedule, the constant schedule of ``chunk_steps``, and
   one chunk: the worker's own limit; the difference gives the cost of one
   energy check, the one-step run the cost per run), against a new
   ``liggghts`` process per run, and the bare simulator: the same spheres
   with nothing but integration and forces, CPU per step from two run
   lengths (start-up cancels). Worker and process must end alike (verdict,
   final kinetic energy).
2. ``sample``: DOE points spread over E, beta, geometry and velocity, both
   damping conventions, each bisected once per variant of the study's
   settings (``constant``: every run full length, the energy checked every
   ``chunk_steps``; ``full``: every run full length; ``model``: the study's
   run lengths; ``full16000`` / ``model16000``: 16000 steps after contact;
   ``bracket1.004``: the study's run lengths from a first bracket of
   ``[pred / 1.004, pred * sqrt(1.004)]`` instead of 1.01):
   runs, steps, CPU, and each variant's dt_crit against the first
   variant's (same, and the largest and mean relative difference).
3. ``bond``: the same run of section 1 with each bond law of the deck
   (``composite``, ``fork``, ``guo``: ``bond_style fiber``), every one in
   LIGGGHTS built from source (``src/liggghts/build.sh``; the library
   ``FIBERDT_LIGGGHTS_LIBRARY`` names, else the cached build), at 0.99 x
   each bond's own predicted step: ms CPU per run (a run of 1 step after
   contact: the per-run cost), us CPU per step (the whole run), and each
   over the composite fiber's.

    .venv/bin/python benchmarks/liggghts.py [--quick] [--sections run sample bond]
        [--steps 8000] [--repeats 5] [--points 30] [--variants full model] [--out DIR]

``--quick`` runs every section on the same code paths in seconds (short
runs, one point per convention); ``tests/test_benchmarks.py`` runs it.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import pandas as pd

from fiberdt.liggghts.capi import LIBRARY_VARIABLE, liggghts_environment, require_liggghts_binary
from fiberdt.liggghts.deck import BONDS, DATA_FILE, Case, data_file, run_request, setup_commands, write_case
from fiberdt.liggghts.experiments import Experiment, excited_families, predicted_step
from fiberdt.liggghts.worker import Worker, check_steps
from fiberdt.physics.amplification import packaged_maps
from fiberdt.study.config import load_study
from fiberdt.study.design import spread_indices

REPO = Path(__file__).resolve().parents[1]
#: The DOE's case of section 1.
CASE = {"geometry": "crosswise", "youngs_modulus": 1e9, "beta": 50.0, "velocity": 1.0, "damping_mass": "full", "factor": 0.99}
VARIANTS = {
    "constant": {"run_length": "full", "chunk_growth": 1.0},
    "full": {"run_length": "full"},
    "model": {"run_length": "model"},
    "full16000": {"run_length": "full", "steps": 16000},
    "model16000": {"run_length": "model", "steps": 16000},
    "bracket1.004": {"run_length": "model", "bracket": 1.004},
}


def load() -> str:
    return "load {:.2f} {:.2f} {:.2f}".format(*os.getloadavg())


def cpu_seconds(pid: int | None) -> float:
    """User plus system CPU seconds of process ``pid`` so far (0 if gone)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except (OSError, TypeError):
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def children_cpu() -> float:
    """User plus system CPU seconds of this process's waited-for children."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def study_case(study, maps, spec=CASE, bond: str = "composite"):
    """The case of ``spec`` in ``study`` with ``bond``'s law, its step and its predicted step."""
    setup = replace(study.liggghts.setup, bond=bond)
    fiber = setup.fiber(study.material, spec["youngs_modulus"], spec["beta"], spec["damping_mass"])
    case = Case.of(setup, fiber, spec["velocity"], spec["geometry"])
    predicted, _ = predicted_step(maps, fiber, excited_families(case), setup.model, bond)
    return case, spec["factor"] * predicted, predicted


def bare_deck(case: Case, dt: float, steps: int) -> str:
    """The case's deck with nothing but integration and forces: no computes,
    thermo of the step number at the start and end only, one ``run``."""
    commands = [c for c in setup_commands(case, dt) if not c.startswith(("compute ", "variable "))]
    return "\n".join([*commands, "thermo_style custom step", "thermo 0", f"run {steps}"]) + "\n"


def bare_step_cpu(case: Case, dt: float, steps: int, repeats: int) -> tuple[float, float]:
    """The bare simulator as a ``liggghts`` process: CPU seconds per step
    (from runs of ``steps`` and ``4 steps``, so the start-up cancels; median
    of ``repeats``) and LIGGGHTS' own loop time per step of the longer run (wall)."""
    liggghts, env = require_liggghts_binary(), liggghts_environment()
    slopes, loops = [], []
    with tempfile.TemporaryDirectory(prefix="liggghts-bare-") as directory:
        (Path(directory) / DATA_FILE).write_text(data_file(case))
        for _ in range(repeats):
            cpu = {}
            for n in (steps, 4 * steps):
                (Path(directory) / "in.bare").write_text(bare_deck(case, dt, n))
                before = children_cpu()
                out = subprocess.run(
                    [liggghts, "-in", "in.bare", "-log", "none"], cwd=directory, env=env, capture_output=True, text=True, check=True
                ).stdout
                cpu[n] = children_cpu() - before
            slopes.append((cpu[4 * steps] - cpu[steps]) / (3 * steps))
            loops.append(float(re.search(r"Loop time of (\S+)", out).group(1)) / (4 * steps))
    return statistics.median(slopes), statistics.median(loops)


def worker_run_cpu(worker: Worker, request: dict, repeats: int):
    """(CPU s, wall s, last result) per run, over ``repeats`` runs of
    ``request`` in the worker: the CPU the worker reports for each run, or
    (a worker that reports none, another checkout's) the worker process's
    CPU over all of them."""
    worker.run(request)  # warm: the child is started, caches filled
    before, wall = cpu_seconds(worker.pid), time.perf_counter()
    results = [worker.run(request) for _ in range(repeats)]
    wall = (time.perf_counter() - wall) / repeats
    reported = [r.cpu_s for r in results]
    cpu = statistics.median(reported) if all(c == c for c in reported) else (cpu_seconds(worker.pid) - before) / repeats
    return cpu, wall, results[-1]


def process_run_cpu(case: Case, dt: float, steps: int, repeats: int):
    """(median CPU s, median wall s, final kinetic energy) of a new ``liggghts`` process per run."""
    liggghts, env = require_liggghts_binary(), liggghts_environment()
    total = case.approach_steps(dt) + steps
    cpus, walls = [], []
    with tempfile.TemporaryDirectory(prefix="liggghts-process-") as directory:
        write_case(case, directory, dt, steps, thermo_every=total)
        for _ in range(repeats):
            cpu, wall = children_cpu(), time.perf_counter()
            out = subprocess.run(
                [liggghts, "-in", "in.fibers", "-log", "none"], cwd=directory, env=env, capture_output=True, text=True, check=True
            ).stdout
            walls.append(time.perf_counter() - wall)
            cpus.append(children_cpu() - cpu)
    final = [line.split() for line in out.splitlines() if line.strip().startswith(f"{total} ")]
    energy = float(final[-1][3]) if final else float("nan")
    return statistics.median(cpus), statistics.median(walls), energy


#: A worker child without the pipes: ``runs`` runs of one request (stdin,
#: JSON) through ``worker._run_case``, LIGGGHTS' screen to stdout.
COUNTED_RUNS = """
import json, sys
from pathlib import Path
from fiberdt.liggghts import worker
from fiberdt.liggghts.capi import Liggghts
request, runs = json.loads(sys.stdin.read()), int(sys.argv[1])
lmp = Liggghts("-log", "none")
for _ in range(runs):
    worker._run_case(lmp, Path.cwd(), request)
"""


def instructions_per_run(request: dict, repeats: int) -> float:
    """Instructions of one run of ``request`` in a worker's instance
    (``valgrind --tool=callgrind``, independent of the load): a child that
    runs it ``1 + repeats`` times against one that runs it once, so that
    start-up, imports and the first run's allocations cancel."""
    totals = []
    with tempfile.TemporaryDirectory(prefix="liggghts-callgrind-") as directory:
        for runs in (1, 1 + repeats):
            out = Path(directory) / f"callgrind.{runs}"
            command = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", sys.executable, "-c", COUNTED_RUNS, str(runs)]
            # read and written: the worker cuts its screen (fd 1) to its tail
            with open(Path(directory) / "screen.txt", "w+") as screen:
                done = subprocess.run(
                    command,
                    input=json.dumps(request).encode(),
                    cwd=directory,
                    env=liggghts_environment(),
                    stdout=screen,
                    stderr=subprocess.PIPE,
                )
            if done.returncode != 0:
                raise SystemExit(f"the counted runs failed: {done.stderr.decode(errors='replace')[-2000:]}")
            totals.append(int(re.search(r"^summary: (\d+)", out.read_text(), re.MULTILINE).group(1)))
    return (totals[1] - totals[0]) / repeats


def every_step_neighbor_checks(request: dict) -> dict:
    """``request`` with LIGGGHTS' default neighbor checks (every step)."""
    commands = ["neigh_modify delay 0" if c.startswith("neigh_modify ") else c for c in request["commands"]]
    return {**request, "commands": commands}


def run_section(study, maps, steps: int, repeats: int, instructions: bool = False) -> dict:
    """Section 1 (with ``instructions``: each worker run counted under
    callgrind as well); returns the figures it printed."""
    settings = study.liggghts.bisection
    case, dt, _ = study_case(study, maps)
    total = case.approach_steps(dt) + steps
    growing = {"chunk": settings.chunk, "chunk_growth": settings.chunk_growth, "chunk_max": settings.chunk_max}
    constant = {"chunk": settings.chunk}
    variants = {
        f"the study's: checks after {settings.chunk} steps, x{settings.chunk_growth:g} up to {settings.chunk_max}": (growing, False),
        f"checks every {settings.chunk} steps": (constant, False),
        f"checks every {settings.chunk} steps, neighbor check every step": (constant, True),
        "one chunk (the worker's limit)": ({"chunk": total}, False),
        "1 step after contact (the cost per run)": ({"chunk": settings.chunk}, False),
    }
    print(f"[run] {case.geometry}, E = {CASE['youngs_modulus']:g} Pa, beta = {CASE['beta']:g}, {CASE['velocity']:g} m/s, ", end="")
    print(f"dt = {CASE['factor']} x prediction, {total} steps ({case.approach_steps(dt)} of approach), {repeats} repeats; {load()}")
    figures = {}
    with tempfile.TemporaryDirectory(prefix="liggghts-bench-") as workdir, Worker(workdir) as worker:
        for name, (schedule, every_step) in variants.items():
            length = 1 if name.startswith("1 step") else steps
            request = run_request(case, dt, length, ke_tolerance=settings.ke_tolerance, **schedule)
            if every_step:
                request = every_step_neighbor_checks(request)
            cpu, wall, result = worker_run_cpu(worker, request, repeats if length > 1 else 10 * repeats)
            checks = len(check_steps(request["steps"], schedule["chunk"], schedule.get("chunk_growth", 1.0), schedule.get("chunk_max")))
            figures[name] = {"cpu": cpu, "checks": checks, "result": result, "steps": request["steps"]}
            line = (
                f"  worker, {name:62s} {1e3 * cpu:7.2f} ms CPU/run ({1e3 * wall:7.2f} wall) "
                f"{1e6 * cpu / request['steps']:6.2f} us/step, {checks:3d} checks, {result.verdict}"
            )
            if instructions:
                figures[name]["instructions"] = count = instructions_per_run(request, 1)
                line += f"; {count / 1e6:8.2f} M instructions/run, {count / request['steps']:7.0f}/step"
            print(line, flush=True)
    study_run, constant_run, _, single, one_step = figures.values()
    per_check = (constant_run["cpu"] - single["cpu"]) / max(1, constant_run["checks"] - single["checks"])
    process_cpu, process_wall, process_energy = process_run_cpu(case, dt, steps, repeats)
    bare, loop = bare_step_cpu(case, dt, steps, max(3, repeats // 2))
    in_worker = (single["cpu"] - one_step["cpu"]) / (single["steps"] - one_step["steps"])
    print(f"  worker, per energy check (checks every {settings.chunk} steps against one chunk): {1e6 * per_check:7.2f} us CPU")
    process_step = 1e6 * process_cpu / total
    print(f"  new liggghts process per run: {1e3 * process_cpu:7.2f} ms CPU/run ({1e3 * process_wall:.2f} wall) {process_step:.2f} us/step")
    print(f"  bare simulator (integration and forces only), liggghts process: {1e6 * bare:6.2f} us CPU/step (loop {1e6 * loop:.2f})")
    print(f"  bare simulator in the worker (one chunk less the short run):   {1e6 * in_worker:6.2f} us CPU/step")
    print(f"  the study's run over the bare limit (worker):                  {study_run['cpu'] / total / in_worker:6.3f} x")
    if instructions:
        check_count = (constant_run["instructions"] - single["instructions"]) / max(1, constant_run["checks"] - single["checks"])
        bare_count = (single["instructions"] - one_step["instructions"]) / (single["steps"] - one_step["steps"])
        print(f"  instructions: {check_count / 1e3:.1f} k per energy check, {one_step['instructions'] / 1e6:.2f} M per short run, ", end="")
        over = study_run["instructions"] / total / bare_count
        print(f"{bare_count:.0f} per step of the bare simulator in the worker; the study's run {over:.3f} x that")
    print(f"  worker: {study_run['result'].verdict}, {study_run['result'].steps} steps; process: final KE {process_energy:.9g} J; {load()}")
    if not (study_run["result"].stable and process_energy == process_energy):
        raise SystemExit("the worker and the process did not both run the case stably to its end")
    return {
        "us_per_step": 1e6 * study_run["cpu"] / total,
        "bare_us_per_step": 1e6 * in_worker,
        "per_check_us": 1e6 * per_check,
        "per_run_ms": 1e3 * one_step["cpu"],
    }


def bare_in_worker(steps: int, repeats: int, config: str | Path = REPO / "config" / "config.yaml") -> float:
    """The bare simulator's CPU per step (us) in the worker, on the DOE's
    case of section 1: one chunk of ``steps`` after contact less a run of 1
    step after contact (the per-run cost and the approach cancel)."""
    study, maps = load_study(config), packaged_maps("vv")
    case, dt, _ = study_case(study, maps)
    settings = study.liggghts.bisection
    total = case.approach_steps(dt) + steps
    with tempfile.TemporaryDirectory(prefix="liggghts-bare-") as workdir, Worker(workdir) as worker:
        long, _, _ = worker_run_cpu(worker, run_request(case, dt, steps, chunk=total, ke_tolerance=settings.ke_tolerance), repeats)
        short, _, _ = worker_run_cpu(worker, run_request(case, dt, 1, chunk=total, ke_tolerance=settings.ke_tolerance), 10 * repeats)
    return 1e6 * (long - short) / (steps - 1)


POINT_COLUMNS = ["damping_mass", "youngs_modulus", "beta", "velocity", "geometry"]


def doe_runs(doe: pd.DataFrame, runs: int) -> pd.DataFrame:
    """``runs`` runs of a DOE table, spread evenly over every run its
    bisections made (``verdict_history``, in the table's order): each with
    its point's columns, its step ``dt``, the steps it ran in all (approach
    included) and whether it was stable."""
    every = []
    for point, history in zip(doe[POINT_COLUMNS].to_dict("records"), doe.verdict_history, strict=True):
        every += [
            {**point, "dt": t["dt"], "total_steps": int(t["steps"]), "stable": bool(t["stable"])}
            for t in json.loads(history)
            if int(t["steps"]) > 0
        ]
    return pd.DataFrame([every[i] for i in spread_indices(min(runs, len(every)), len(every))])


def doe_bare_step(doe: pd.DataFrame, bond: str, runs: int, repeats: int, config: str | Path = REPO / "config" / "config.yaml"):
    """The DOE's own runs against the bare simulator: (us CPU per step as the
    study runs them, :meth:`Experiment.run` with its energy checks; us CPU
    per step of the same runs as one chunk each, less a run of 1 step after
    contact, per step after contact: the physics of a step in contact alone,
    which the approach's steps cost no more than) over :func:`doe_runs` of
    ``doe`` (``bond``'s deck; the fork's and Guo's through the build from
    source, as the study runs them), medians of ``repeats``. Each run is as
    long as it was in the DOE (an unstable one up to the check that stopped
    it: its checks are a prefix of the DOE run's), so the mix of cases, steps
    and contacts is the DOE's, not one case's; a run that does not end as
    the DOE's did (its verdict, its steps) stops the measurement."""
    study = load_study(config)
    as_run = bare = steps = contact_steps = 0.0
    with tempfile.TemporaryDirectory(prefix="liggghts-doe-bare-") as workdir, Worker(workdir) as worker:
        experiment = Experiment(worker, packaged_maps("vv"), study.material, study.liggghts.setup_of(bond), study.liggghts.bisection)
        settings = experiment.settings

        def cpu(results: list) -> float:
            failed = [r for r in results if r.verdict in ("error", "timeout")]
            if failed:
                raise SystemExit(f"a DOE run measured again ended in {failed[0].verdict}: {failed[0].reason}")
            return statistics.median(r.cpu_s for r in results)

        for run in doe_runs(doe, runs).itertuples():
            case = Case.of(experiment.setup, experiment.fiber(run.youngs_modulus, run.beta, run.damping_mass), run.velocity, run.geometry)
            after = run.total_steps - case.approach_steps(run.dt)
            if after < 2:  # stopped before contact: no step in contact to measure
                continue
            again = [experiment.run(case, run.dt, after) for _ in range(repeats)]
            if any(r.steps != run.total_steps or r.stable != run.stable for r in again):
                r = again[0]
                raise SystemExit(
                    f"the DOE's run at dt = {run.dt:g} s ({run.geometry}, E = {run.youngs_modulus:g}, beta = {run.beta:g}) ran "
                    f"{r.steps} steps, {r.verdict}, again; in the DOE {run.total_steps}, {'stable' if run.stable else 'unstable'}"
                )
            one_chunk = {"chunk": run.total_steps, "ke_tolerance": settings.ke_tolerance, "energy": settings.energy}
            chunk = cpu([worker.run(run_request(case, run.dt, after, **one_chunk)) for _ in range(repeats)])
            short = cpu([worker.run(run_request(case, run.dt, 1, **one_chunk)) for _ in range(repeats)])
            as_run += cpu(again)
            bare += chunk - short
            steps += run.total_steps
            contact_steps += after - 1
    if not contact_steps:
        raise SystemExit(f"none of the {runs} DOE runs sampled reached contact: nothing to measure")
    return 1e6 * as_run / steps, 1e6 * bare / contact_steps


def built_library() -> str:
    """The library of LIGGGHTS built from source: the one
    ``FIBERDT_LIGGGHTS_LIBRARY`` names, else the cached build of the current
    sources (``src/liggghts/build.sh --print-library``)."""
    if os.environ.get(LIBRARY_VARIABLE):
        return os.environ[LIBRARY_VARIABLE]
    done = subprocess.run([str(REPO / "src" / "liggghts" / "build.sh"), "--print-library"], capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise SystemExit(f"the bond section needs LIGGGHTS built from source (make setup): {done.stderr.strip()[-500:]}")
    return done.stdout.strip()


def bond_section(study, maps, steps: int, repeats: int) -> dict:
    """Section 3: the DOE's case with each bond law, one worker each, all
    on the library built from source; returns the figures it printed."""
    library = built_library()
    settings = study.liggghts.bisection
    schedule = {"chunk": settings.chunk, "chunk_growth": settings.chunk_growth, "chunk_max": settings.chunk_max}
    print(f"[bond] {CASE['geometry']}, E = {CASE['youngs_modulus']:g} Pa, beta = {CASE['beta']:g}, {CASE['velocity']:g} m/s, ", end="")
    print(f"dt = {CASE['factor']} x each bond's prediction, {steps} steps after contact, {repeats} repeats; {library}; {load()}")
    figures = {}
    saved = os.environ.get(LIBRARY_VARIABLE)
    os.environ[LIBRARY_VARIABLE] = library  # the workers of this section load it
    try:
        for bond in BONDS:
            case, dt, _ = study_case(study, maps, bond=bond)
            full = run_request(case, dt, steps, ke_tolerance=settings.ke_tolerance, **schedule)
            short = run_request(case, dt, 1, ke_tolerance=settings.ke_tolerance, **schedule)
            with tempfile.TemporaryDirectory(prefix=f"liggghts-bond-{bond}-") as workdir, Worker(workdir) as worker:
                run_cpu, _, result = worker_run_cpu(worker, full, repeats)
                per_run, _, _ = worker_run_cpu(worker, short, 10 * repeats)
            figures[bond] = {"ms_per_run": 1e3 * per_run, "us_per_step": 1e6 * run_cpu / full["steps"], "verdict": result.verdict}
    finally:
        if saved is None:
            del os.environ[LIBRARY_VARIABLE]
        else:
            os.environ[LIBRARY_VARIABLE] = saved
    base = figures["composite"]
    for bond, f in figures.items():
        print(
            f"  {bond:9s} bond: {f['ms_per_run']:7.3f} ms CPU per run (1 step after contact), {f['us_per_step']:6.2f} us CPU/step "
            f"over {steps} steps, {f['us_per_step'] / base['us_per_step']:5.3f} x the composite fiber's per step, {f['verdict']}"
        )
    print(f"  {load()}")
    if any(f["verdict"] != "stable" for f in figures.values()):
        raise SystemExit("a bond's run below its predicted step was not stable")
    return figures


def sample_points(study, per_group: int) -> list[tuple[float, float, float, str]]:
    """``per_group`` DOE points per (geometry, velocity), spread over E and
    beta, each group shifted so that the groups see different levels; beta
    = 0 included."""
    points = study.liggghts_points()
    groups = sorted({(g, v) for _, _, v, g in points})
    sample = []
    for number, (geometry, velocity) in enumerate(groups):
        group = [p for p in points if (p[3], p[2]) == (geometry, velocity)]
        shift = 17 * number
        sample += [group[(shift + i) % len(group)] for i in spread_indices(per_group, len(group))]
    return sample


def bisect_sample(study, maps, settings, points, damping_mass) -> pd.DataFrame:
    """The sample bisected with ``settings`` through one worker: one row per point."""
    rows = []
    with tempfile.TemporaryDirectory(prefix="liggghts-sample-") as workdir, Worker(workdir, timeout=study.liggghts.timeout) as worker:
        experiment = Experiment(worker, maps, study.material, study.liggghts.setup, settings)
        for youngs_modulus, beta, velocity, geometry in points:
            fiber = experiment.fiber(youngs_modulus, beta, damping_mass)
            case = Case.of(experiment.setup, fiber, velocity, geometry)
            guess, _ = experiment.predicted(fiber, excited_families(case))
            if worker.pid is None:
                worker.run(run_request(case, guess / 2, 1, chunk=1, ke_tolerance=1.0))  # start the child
            pid, child, own = worker.pid, cpu_seconds(worker.pid), time.process_time()
            result = experiment.bisect(case, guess)
            child = cpu_seconds(pid) - child if worker.pid == pid else float("nan")
            rows.append(
                {
                    "damping_mass": damping_mass,
                    "youngs_modulus": youngs_modulus,
                    "beta": beta,
                    "velocity": velocity,
                    "geometry": geometry,
                    "dt_predicted": guess,
                    "dt_crit": result.dt_stable,
                    "runs": result.runs,
                    "stable_runs": sum(t.stable for t in result.trials),
                    "steps": result.steps,
                    "cpu_s": child + time.process_time() - own,
                }
            )
    return pd.DataFrame(rows)


def sample_section(study, maps, points, variants: list[str], out: Path | None, quick_steps: int | None) -> pd.DataFrame:
    """Section 2 on ``points``; returns the comparison table it printed."""
    print(f"[sample] {len(points)} DOE points x {len(study.damping_masses)} damping conventions; {load()}")
    frames = {}
    for name in variants:
        settings = replace(study.liggghts.bisection, **VARIANTS[name])
        if quick_steps is not None:
            settings = replace(
                settings, steps=min(settings.steps, quick_steps), decaying_steps=min(settings.decaying_steps, quick_steps // 4)
            )
        path = out / f"{name}.csv" if out else None
        if path is not None and path.exists():
            frames[name] = pd.read_csv(path)
            continue
        before = load()
        frames[name] = frame = pd.concat(
            [bisect_sample(study, maps, settings, points, dm) for dm in study.damping_masses], ignore_index=True
        )
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            frame.to_csv(path, index=False)
        print(f"  {name}: {frame.cpu_s.sum():.1f} s CPU ({before} -> {load()})", flush=True)
    first = frames[variants[0]]
    rows = []
    for name, frame in frames.items():
        ratio = frame.dt_crit / first.dt_crit - 1.0
        damped = frame.beta > 0
        rows.append(
            {
                "variant": name,
                "bisections": len(frame),
                f"same dt_crit as {variants[0]}": int((frame.dt_crit == first.dt_crit).sum()),
                "max |rel diff|": ratio.abs().max(),
                "mean rel diff (beta > 0)": ratio[damped].mean(),
                "runs": int(frame.runs.sum()),
                "stable runs": int(frame.stable_runs.sum()),
                "steps": int(frame.steps.sum()),
                "cpu_s": frame.cpu_s.sum(),
                "us/step": 1e6 * frame.cpu_s.sum() / frame.steps.sum(),
            }
        )
    table = pd.DataFrame(rows)
    print(table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    for name, frame in frames.items():
        moved = frame[frame.dt_crit != first.dt_crit]
        shifts = (moved.dt_crit / first.dt_crit[moved.index] - 1.0).round(5)
        for shift, count in shifts.value_counts().sort_index().items():
            undamped = int((moved.beta[shifts == shift] == 0).sum())
            print(f"  {name}: {count} points {shift:+.3%} against {variants[0]} ({undamped} of them at beta = 0)")
    return table


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default=str(REPO / "config" / "config.yaml"))
    parser.add_argument("--quick", action="store_true", help="every section in seconds (short runs, one point per convention)")
    parser.add_argument("--sections", nargs="*", default=["run", "sample", "bond"], choices=["run", "sample", "bond"])
    parser.add_argument("--steps", type=int, default=8000, help="steps after contact of the run of section 1")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--points", type=int, default=5, help="sample points per geometry and velocity")
    parser.add_argument("--variants", nargs="*", default=["full", "model"], choices=list(VARIANTS))
    parser.add_argument("--out", type=Path, help="keep each variant's sample here (and reuse it)")
    parser.add_argument("--worker-src", type=Path, help="the worker process imports fiberdt from here (another checkout's src)")
    parser.add_argument("--instructions", action="store_true", help="count each worker run's instructions (valgrind; minutes)")
    args = parser.parse_args(argv)
    # the worker and the counted children run elsewhere: absolute paths only
    paths = [str(args.worker_src)] if args.worker_src else os.environ.get("PYTHONPATH", "").split(os.pathsep)
    os.environ["PYTHONPATH"] = os.pathsep.join(str(Path(p).resolve()) for p in paths if p)
    study = load_study(args.config)
    maps = packaged_maps("vv")
    if args.quick:
        args.steps, args.repeats, args.points = 200, 1, 1
    if "run" in args.sections:
        run_section(study, maps, args.steps, args.repeats, args.instructions)
    if "sample" in args.sections:
        # quick: one damped collision per convention, short runs: the same bisections, in seconds
        quick = [(study.youngs_moduli[0], study.betas[-1], study.liggghts.velocities[0], "head_on")]
        points = quick if args.quick else sample_points(study, args.points)
        sample_section(study, maps, points, args.variants, args.out, 400 if args.quick else None)
    if "bond" in args.sections:
        bond_section(study, maps, args.steps, args.repeats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
