"""A long-lived LIGGGHTS worker process and its client.

One LIGGGHTS instance (ctypes, :mod:`.library`) runs case after case in a
child process, reset with ``clear``: a run costs milliseconds instead of the
~0.3 s start-up of a ``liggghts`` process. Because a LIGGGHTS error ends its
host with no exception, the instance never lives in the caller's process:
:class:`Worker` talks to the child over pipes, notices when it dies, records
the run as unstable with the LIGGGHTS error line as reason, and starts a fresh
child for the next run.

Protocol: one JSON request per line on the child's stdin, one JSON response
per line on a duplicate of its original stdout. The child's own fd 1 and 2
(LIGGGHTS' screen) go, unbuffered, to ``screen.txt`` in the worker directory,
truncated at the start of each case, so the error of a crashed case is there.
"""

from __future__ import annotations

import ctypes
import json
import math
import os
import select
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from .library import INSTALL_HINT, LiggghtsNotFound, require_liggghts_binary

SCREEN_FILE = "screen.txt"


@dataclass(frozen=True)
class RunResult:
    stable: bool
    steps: int
    max_energy_ratio: float
    reason: str
    wall_s: float


# ---------------------------------------------------------------- the child


def _run_case(lmp, workdir: Path, request: dict) -> dict:
    start = time.perf_counter()
    (workdir / request["data_name"]).write_text(request["data"])
    lmp.command("clear")
    for command in request["commands"]:
        lmp.command(command)
    lmp.command("thermo 0")
    lmp.command("run 0")
    initial = lmp.compute_scalar("ke") + lmp.compute_scalar("rke")
    limit = initial * (1.0 + request["ke_tolerance"])
    steps, chunk = int(request["steps"]), int(request["chunk"])
    done, peak = 0, initial
    reason = "stable"
    stable = True
    while done < steps:
        n = min(chunk, steps - done)
        lmp.command(f"run {n} pre no post no")
        done += n
        energy = lmp.compute_scalar("ke") + lmp.compute_scalar("rke")
        if not math.isfinite(energy):
            stable, reason = False, f"kinetic energy not finite at step {done}"
            break
        peak = max(peak, energy)
        if energy > limit:
            stable = False
            reason = f"kinetic energy {energy / initial:.6g} x initial at step {done}"
            break
    return {
        "stable": stable,
        "steps": done,
        "max_energy_ratio": peak / initial if initial > 0 else math.inf,
        "reason": reason,
        "wall_s": time.perf_counter() - start,
    }


def _child_main(workdir: str) -> None:
    workdir_path = Path(workdir)
    workdir_path.mkdir(parents=True, exist_ok=True)
    os.chdir(workdir_path)
    responses = os.fdopen(os.dup(1), "w", buffering=1)
    screen_fd = os.open(SCREEN_FILE, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    os.dup2(screen_fd, 1)
    os.dup2(screen_fd, 2)
    # LIGGGHTS writes its screen (and its last words before MPI_Abort) with C
    # stdio: unbuffered, they reach the file even when the process dies.
    libc = ctypes.CDLL(None)
    libc.setvbuf.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_size_t]
    for stream in ("stdout", "stderr"):
        libc.setvbuf(ctypes.c_void_p.in_dll(libc, stream), None, 2, 0)  # _IONBF
    from .library import Liggghts

    lmp = Liggghts("-log", "none")
    responses.write(json.dumps({"ready": True}) + "\n")
    for line in sys.stdin:
        request = json.loads(line)
        os.ftruncate(1, 0)
        os.lseek(1, 0, os.SEEK_SET)
        responses.write(json.dumps(_run_case(lmp, workdir_path, request)) + "\n")


# --------------------------------------------------------------- the client


class Worker:
    """Client of one worker child; replaces the child whenever it dies."""

    def __init__(self, workdir: str | Path, *, timeout: float = 600.0, log=None) -> None:
        require_liggghts_binary()
        self.workdir = Path(workdir)
        self.timeout = timeout
        self.log = log
        self.restarts = 0
        self._process: subprocess.Popen | None = None

    @property
    def pid(self) -> int | None:
        return self._process.pid if self._process else None

    def _start(self) -> None:
        self.workdir.mkdir(parents=True, exist_ok=True)
        env = dict(os.environ, OMPI_MCA_ess_singleton_isolated="1", OMP_NUM_THREADS="1")
        self._process = subprocess.Popen(
            [sys.executable, "-m", "fiberdt.liggghts.worker", str(self.workdir)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            bufsize=1,
            env=env,
        )
        ready = self._read_line(60.0)
        if ready is None:
            detail = self._last_error() or f"exit status {self._process.poll()}"
            self._process = None
            raise LiggghtsNotFound(f"the LIGGGHTS worker did not start: {detail}; {INSTALL_HINT}")

    def _read_line(self, timeout: float) -> str | None:
        assert self._process is not None and self._process.stdout is not None
        ready, _, _ = select.select([self._process.stdout], [], [], timeout)
        if not ready:
            return None
        line = self._process.stdout.readline()
        return line or None

    def _last_error(self) -> str:
        screen = self.workdir / SCREEN_FILE
        try:
            lines = screen.read_text(errors="replace").splitlines()
        except OSError:
            return ""
        errors = [line.strip() for line in lines if line.startswith("ERROR")]
        return errors[-1] if errors else ""

    def _discard(self, reason: str) -> str:
        """The child is dead or hung: reap it and say why."""
        process = self._process
        self._process = None
        self.restarts += 1
        if process.poll() is None:
            process.kill()
        code = process.wait()
        detail = self._last_error()
        if code < 0:
            status = f"killed by signal {signal.Signals(-code).name}"
        else:
            status = f"exit status {code}"
        message = f"LIGGGHTS worker {reason} ({status})" + (f": {detail}" if detail else "")
        if self.log:
            self.log(f"worker replaced: {message}")
        return message

    def run(self, request: dict) -> RunResult:
        if self._process is None or self._process.poll() is not None:
            if self._process is not None:
                self._discard("had died")
            self._start()
        start = time.perf_counter()
        try:
            self._process.stdin.write(json.dumps(request) + "\n")
            self._process.stdin.flush()
        except BrokenPipeError:
            pass
        line = self._read_line(self.timeout)
        if line is None:
            reason = "died" if self._process.poll() is not None else f"timed out after {self.timeout:g} s"
            message = self._discard(reason)
            return RunResult(False, 0, math.nan, message, time.perf_counter() - start)
        return RunResult(**json.loads(line))

    def close(self) -> None:
        if self._process is not None:
            self._process.stdin.close()
            try:
                self._process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait()
            self._process = None

    def __enter__(self) -> Worker:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def run_request(case, dt: float, steps: int, *, chunk: int, ke_tolerance: float) -> dict:
    """The worker request of one run of ``case`` at step ``dt``."""
    from .deck import DATA_FILE, data_file, setup_commands

    return {
        "data_name": DATA_FILE,
        "data": data_file(case),
        "commands": setup_commands(case, dt, DATA_FILE),
        "steps": case.approach_steps(dt) + steps,
        "chunk": chunk,
        "ke_tolerance": ke_tolerance,
    }


if __name__ == "__main__":
    _child_main(sys.argv[1])
