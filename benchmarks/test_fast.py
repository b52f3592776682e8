"""Wall time of ``make test-fast`` (target: under a minute on two cores), as
a user runs it: ``make`` itself, so the command timed is the Makefile's and
no copy of it, with this interpreter's environment (``BIN=``) and without
its ``setup`` prerequisite (``-o setup``: the check that Debian's packages,
the venv and the LIGGGHTS library are there, not part of the tests). It
prints the wall time of each of ``--repeat`` runs (default 1), pytest's
summary line, the number of cores and the load average before and after,
which says what else ran. ``--quick`` runs one test file the same way.

    .venv/bin/python benchmarks/test_fast.py [--repeat N] [--quick]
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--quick", action="store_true", help="one test file (a smoke test of the benchmark)")
    args = parser.parse_args(argv)
    command = ["make", "-s", "-o", "setup", f"BIN={Path(sys.executable).parent}", "test-fast"]
    env = dict(os.environ)
    if args.quick:
        env["PYTEST_ADDOPTS"] = f"{env.get('PYTEST_ADDOPTS', '')} tests/test_limits.py".strip()
    print(f"cores: {os.cpu_count()}, load before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    for run in range(args.repeat):
        start = time.perf_counter()
        result = subprocess.run(command, cwd=REPO, capture_output=True, text=True, env=env)
        wall = time.perf_counter() - start
        summary = [line for line in result.stdout.splitlines() if re.search(r"\d+ (passed|failed)", line)]
        print(f"run {run + 1}: {wall:.1f} s wall, exit {result.returncode}: {summary[-1] if summary else 'no summary'}")
        if result.returncode != 0:
            sys.stdout.write(result.stdout[-4000:] + result.stderr[-4000:])
            return result.returncode
    print(f"load after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
