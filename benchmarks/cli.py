"""Benchmark of the ``fiberdt`` command as a user runs it: a new process
each time, the median wall time of ``--repeat`` runs (default 11) of

* ``python -c pass`` and ``import fiberdt.cli`` (what every run pays
  before it computes anything),
* ``fiberdt timestep`` for the README's fiber (11 spheres; target: under
  0.3 s) and for the default fiber without ``--spheres`` (the infinite
  fiber),
* ``fiberdt check`` of the README's fork-syntax input script (``--bond guo``
  where this version has no fork bond).

It prints wall and CPU time (user + system of the child), and the load
average before and after, which says what else ran.

The package's bytecode is compiled first, as ``pip install`` does: an
editable checkout under ``PYTHONDONTWRITEBYTECODE=1`` (set on some
machines) would otherwise compile every module on every run, 0.08 s of
each. ``--source`` skips that and times the uncompiled checkout.
``--quick`` runs each case once (a smoke test of the same code paths).

    .venv/bin/python benchmarks/cli.py [--repeat N] [--quick] [--source]
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from fiberdt.physics.bonds import BOND_MODELS

REPO = Path(__file__).resolve().parents[1]
FIBER = ["--youngs", "5e9", "--radius", "1e-3", "--density", "2500", "--beta", "10"]


def timed(command: list[str], cwd: Path) -> tuple[float, float]:
    """Wall and CPU (user + system) seconds of one run in a new process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.perf_counter()
    subprocess.run(command, cwd=cwd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    elapsed = time.perf_counter() - started
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return elapsed, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def readme_script() -> str:
    text = (REPO / "README.md").read_text()
    section = text[text.index("## Use it in your own simulation") : text.index("## What the pipeline produces")]
    return re.findall(r"```liggghts\n(.*?)```", section, re.S)[0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=11)
    parser.add_argument("--quick", action="store_true", help="each case once")
    parser.add_argument("--source", action="store_true", help="do not compile the package's bytecode first")
    args = parser.parse_args()
    package = Path(importlib.util.find_spec("fiberdt").origin).parent
    if not args.source:
        subprocess.run([sys.executable, "-m", "compileall", "-q", str(package)], check=True)
    repeat = 1 if args.quick else args.repeat
    fiberdt = [sys.executable, "-m", "fiberdt"]
    bond = [] if "fork" in BOND_MODELS else ["--bond", "guo"]
    cases = [
        ("python -c pass", [sys.executable, "-c", "pass"]),
        ("import fiberdt.cli", [sys.executable, "-c", "import fiberdt.cli"]),
        ("timestep, N = 11 (README)", [*fiberdt, "timestep", *FIBER, "--spheres", "11"]),
        ("timestep, infinite fiber", [*fiberdt, "timestep", *FIBER]),
        ("check in.liggghts (README)", [*fiberdt, "check", "in.liggghts", "--dt", "1e-9", *bond]),
    ]
    print(f"fiberdt command, a new process each time, median of {repeat}; {os.cpu_count()} cores")
    print(f"package {package}: " + ("uncompiled (--source)" if args.source else "bytecode compiled first, as pip install does"))
    print(f"  {'case':30s} {'wall s':>7s} {'CPU s':>7s}   (CPU: user + system of the process, less bent by other load)")
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    with tempfile.TemporaryDirectory() as work:
        Path(work, "in.liggghts").write_text(readme_script())
        for label, command in cases:
            runs = [timed(command, Path(work)) for _ in range(repeat)]
            walls, cpus = [w for w, _ in runs], [c for _, c in runs]
            spread = f"   wall min {min(walls):.3f}, max {max(walls):.3f}" if repeat > 1 else ""
            print(f"  {label:30s} {statistics.median(walls):7.3f} {statistics.median(cpus):7.3f}{spread}")
    print(f"load average after:  {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
