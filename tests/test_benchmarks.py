"""The LIGGGHTS benchmarks run: each one's quick mode (same code paths as the
full benchmark, seconds), so a change that breaks a benchmark fails here.
What they print is checked for its figures, not timed."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

pytestmark = [pytest.mark.liggghts, pytest.mark.slow]


def run_benchmark(name: str, *args: str) -> str:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO / "src"), *filter(None, [os.environ.get("PYTHONPATH")])])}
    result = subprocess.run([sys.executable, str(REPO / "benchmarks" / name), *args], capture_output=True, text=True, env=env, timeout=600)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return result.stdout


def figure(pattern: str, text: str) -> float:
    match = re.search(pattern, text)
    assert match, f"no line matches {pattern!r} in:\n{text}"
    return float(match.group(1))


def test_liggghts_benchmark_quick_mode():
    out = run_benchmark("liggghts.py", "--quick")
    assert figure(r"worker, the study's.*? ([\d.]+) us/step", out) > 0
    assert figure(r"new liggghts process per run: +([\d.]+) ms CPU/run", out) > 0
    assert re.search(r"bare simulator in the worker .*: +-?[\d.]+ us CPU/step", out)
    assert "worker: stable" in out
    # the sample: both run lengths give the same dt_crit on the quick point
    table = out[out.index("variant") :].splitlines()
    rows = {line.split()[0]: line.split() for line in table[1:3]}
    assert set(rows) == {"full", "model"}
    assert rows["full"][1] == rows["model"][1] == rows["full"][2] == rows["model"][2] == "2"
    # the bond laws side by side, on the library built from source
    for bond in ("composite", "fork", "guo"):
        assert figure(rf"{bond} +bond: +([\d.]+) ms CPU per run", out) > 0
        assert figure(rf"{bond} +bond: .*?([\d.]+) us CPU/step", out) > 0
    assert figure(r"composite +bond: .* ([\d.]+) x the composite fiber's per step", out) == 1.0


@pytest.mark.workflow
def test_study_benchmark_quick_mode():
    out = run_benchmark("study.py", "--quick")
    assert figure(r"from scratch, snakemake -j2: ([\d.]+) s wall", out) > 0
    assert "load average" in out
    assert figure(r"Snakemake's own process .*?: ([\d.]+) s CPU", out) > 0
    points = figure(r"LIGGGHTS DOE, composite bond: (\d+) points", out)
    assert points == 4
    assert figure(r"(\d+) runs", out) >= 2 * points
    assert figure(r"the worker's own CPU over every run: ([\d.]+) s", out) > 0
    as_run = figure(r"of its runs again .*?: ([\d.]+) us per step as the worker ran them", out)
    bare = figure(r"bare-simulator limit \(the same runs as one chunk, physics only\): (-?[\d.]+) us per step", out)
    assert as_run > 0 and bare < 2 * as_run
    assert figure(r"shards of every bond \((\d+) jobs\)", out) >= 1


def test_the_doe_runs_sampled_are_spread_over_every_run_of_every_bisection():
    """``doe_runs`` (the bare-simulator limit's sample): every run of the
    verdict histories, in order, none that ran no step, each with its point."""
    import importlib.util
    import json

    import pandas as pd

    spec = importlib.util.spec_from_file_location("liggghts_benchmark", REPO / "benchmarks" / "liggghts.py")
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    history = [
        [
            {"dt": 1e-8, "stable": True, "steps": 520},
            {"dt": 2e-8, "stable": False, "steps": 140},
            {"dt": 3e-8, "stable": False, "steps": 0},
        ],
        [{"dt": 4e-8, "stable": True, "steps": 8001}, {"dt": 5e-8, "stable": False, "steps": 3740}],
    ]
    doe = pd.DataFrame(
        {
            "damping_mass": ["full", "effective"],
            "youngs_modulus": [1e9, 2e9],
            "beta": [0.0, 50.0],
            "velocity": [1.0, 100.0],
            "geometry": ["head_on", "oblique"],
            "verdict_history": [json.dumps(h) for h in history],
        }
    )
    every = bench.doe_runs(doe, 10)
    assert list(every.dt) == [1e-8, 2e-8, 4e-8, 5e-8] and list(every.total_steps) == [520, 140, 8001, 3740]
    assert list(every.stable) == [True, False, True, False] and list(every.geometry) == ["head_on", "head_on", "oblique", "oblique"]
    sample = bench.doe_runs(doe, 2)
    assert len(sample) == 2 and set(sample.dt) <= set(every.dt) and sample.dt.is_unique
