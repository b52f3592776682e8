"""Runs of LIGGGHTS built from Debian's source with the project's styles
(``src/liggghts/build.sh``), each in a child process of its own: a LIGGGHTS
error ends its host process, and a test may kill a run on purpose.

Run as a script, this module is that child: ``liggghts_library.py REQUEST``
reads the JSON request, runs its commands in a fresh instance (through
:class:`fiberdt.liggghts.capi.Liggghts`) and writes the gathered per-atom
arrays to ``result.json`` in the request's directory.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPOSITORY = Path(__file__).resolve().parents[1]
BUILD_SCRIPT = REPOSITORY / "src" / "liggghts" / "build.sh"
DATA_FILE = "bonds.data"
SCREEN_FILE = "screen.txt"
#: per-atom vectors gathered after a run (and the scalars rmass, radius)
GATHERED = ("x", "v", "omega", "f", "torque")


def built_library() -> str | None:
    """The cached library built from the current sources, or None."""
    result = subprocess.run([str(BUILD_SCRIPT), "--print-library"], capture_output=True, text=True, check=False)
    return result.stdout.strip() if result.returncode == 0 else None


def required_built_library() -> str:
    """:func:`built_library`, or the test fails (``make test``,
    FIBERDT_REQUIRE_LIGGGHTS=1) or skips where it is missing."""
    path = built_library()
    if path is None:
        message = "LIGGGHTS built from source is missing: run `make setup` (src/liggghts/build.sh)"
        if os.environ.get("FIBERDT_REQUIRE_LIGGGHTS") == "1":
            pytest.fail(message)
        pytest.skip(message)
    return path


class RunKilled(Exception):
    """The child ended by a signal, as asked."""


def run(
    library: str | None,
    workdir: Path,
    commands: list[str],
    data: str | None = None,
    *,
    kill: bool = False,
    env: dict | None = None,
    scalars: tuple[str, ...] = (),
) -> dict[str, np.ndarray]:
    """Run ``commands`` in a fresh instance of ``library`` (None: the one
    :mod:`fiberdt.liggghts.capi` chooses) in ``workdir`` (``data`` written
    to :data:`DATA_FILE` first), with ``env`` added to the environment; the
    arrays of :data:`GATHERED` after the last command, one row per atom ID,
    and the global scalar of each compute ID of ``scalars`` under its ID.

    ``kill``: the child kills itself (SIGKILL) after the commands, like a
    run killed from outside; returns nothing then, raises if it did not die so.
    """
    workdir.mkdir(parents=True, exist_ok=True)
    if data is not None:
        (workdir / DATA_FILE).write_text(data)
    request = workdir / "request.json"
    request.write_text(json.dumps({"library": library, "commands": commands, "kill": kill, "scalars": list(scalars)}))
    result = workdir / "result.json"
    result.unlink(missing_ok=True)
    from fiberdt.liggghts.capi import liggghts_environment

    child_env = liggghts_environment({**os.environ, **(env or {})})
    child_env["PYTHONPATH"] = os.pathsep.join([str(REPOSITORY / "src"), os.environ.get("PYTHONPATH", "")])
    child = subprocess.run(
        [sys.executable, __file__, str(request)], cwd=workdir, env=child_env, capture_output=True, text=True, check=False
    )
    if kill:
        if child.returncode != -signal.SIGKILL:
            raise AssertionError(f"the run was to be killed, but it ended with {child.returncode}: {child.stderr[-2000:]}")
        return {}
    if child.returncode != 0 or not result.exists():
        screen = (workdir / SCREEN_FILE).read_text(errors="replace")[-3000:] if (workdir / SCREEN_FILE).exists() else ""
        raise RuntimeError(f"LIGGGHTS run failed ({child.returncode}): {child.stderr[-2000:]}\n{screen}")
    return {name: np.array(values) for name, values in json.loads(result.read_text()).items()}


def _child(request_path: str) -> None:
    from fiberdt.liggghts.capi import Liggghts

    request = json.loads(Path(request_path).read_text())
    lmp = Liggghts("-log", "none", "-screen", SCREEN_FILE, library=request["library"])
    for command in request["commands"]:
        lmp.command(command)
    if request["kill"]:
        os.kill(os.getpid(), signal.SIGKILL)
    gathered = {name: lmp.gather(name, 3) for name in GATHERED}
    gathered.update({name: [row[0] for row in lmp.gather(name, 1)] for name in ("rmass", "radius")})
    gathered.update({compute_id: lmp.compute_scalar(compute_id) for compute_id in request["scalars"]})
    lmp.close()
    Path("result.json.tmp").write_text(json.dumps(gathered))
    os.replace("result.json.tmp", "result.json")


if __name__ == "__main__":
    _child(sys.argv[1])
