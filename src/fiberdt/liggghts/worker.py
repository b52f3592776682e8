"""A long-lived LIGGGHTS worker process and its client.

One LIGGGHTS instance (ctypes, :mod:`.capi`) runs case after case in a
child process, reset with ``clear``: a run costs milliseconds instead of the
~0.3 s start-up of a ``liggghts`` process. Because a LIGGGHTS error ends its
host with no exception, the instance never lives in the caller's process:
:class:`Worker` talks to the child over pipes, notices when it dies, and
starts a fresh child for the next run. Each run ends in one verdict
(:data:`.bisection.RUN_VERDICTS`): ``stable``, ``unstable`` (energy growth, or a
LIGGGHTS error that means a blown-up state, :data:`PHYSICS_ERRORS`),
``error`` (any other LIGGGHTS error, or a child that died without one) or
``timeout``.

Protocol: one JSON request per line on the child's stdin, one JSON response
per line on a duplicate of its original stdout. The child's own fd 1 and 2
(LIGGGHTS' screen) go, unbuffered, to ``screen.txt`` in the worker
directory, emptied at the start of each case and cut to its last
:data:`SCREEN_KEEP` bytes once it passes :data:`SCREEN_LIMIT` (looked at
every :data:`TRIM_EVERY` checks), so the error line of a crashed case is
there and the file stays small. The child dies with its parent
(``PR_SET_PDEATHSIG``), so a killed job leaves no orphan.

What a run costs beyond the physics (issue 23, docs/liggghts.md "Cost of a
run"): each check is a ``run N pre no post no`` (LIGGGHTS prints a thermo
header and line at its start and end, and recomputes the forces) plus the
energy read, so the checks come on a schedule that grows
(:func:`check_steps`), thermo prints the step number only (the default
style evaluates a temperature and writes more), and the energy is read
through one bound call (:meth:`.capi.Liggghts.scalar_sum`) of a compute:
the project's ``fiber/vibration`` where the library was built from source.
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
from pathlib import Path

from .bisection import RunResult
from .capi import LiggghtsNotFound, LiggghtsUnavailable, liggghts_environment, require_liggghts_binary

SCREEN_FILE = "screen.txt"
SCREEN_LIMIT = 256 * 1024
SCREEN_KEEP = 16 * 1024
#: Energy checks between two looks at the screen's size: a check prints a
#: few short lines, so the file passes the limit by a few kB at most.
TRIM_EVERY = 50
#: LIGGGHTS errors that mean the state blew up: the step was unstable.
PHYSICS_ERRORS = (
    "Lost atoms",
    "Bond atoms",
    "Out of range atoms",
    "Non-numeric atom coords",
    "Too many neighbor bins",
    "Neighbor list overflow",
)
PR_SET_PDEATHSIG = 1


def die_with_parent(parent: int | None = None, sig: int = signal.SIGKILL) -> None:
    """Ask Linux to send ``sig`` (SIGKILL: to kill) this process when its
    parent dies (a no-op where ``prctl`` is missing); exit at once if the
    parent is already gone: when ``parent`` is given, if it is no longer the
    parent; otherwise if this process was handed to init (pid 1), as a rule
    script is when Snakemake is killed while the script still imports,
    before it gets here."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, sig, 0, 0, 0)
    except (OSError, AttributeError):
        return
    # checked after prctl: a parent that dies from here on sends the signal
    orphaned = os.getppid() != parent if parent is not None else os.getppid() == 1
    if orphaned:
        os._exit(1)


# ---------------------------------------------------------------- the child


def _trim_screen() -> None:
    """Keep the last :data:`SCREEN_KEEP` bytes of the screen file (fd 1)."""
    size = os.fstat(1).st_size
    if size <= SCREEN_LIMIT:
        return
    tail = os.pread(1, SCREEN_KEEP, size - SCREEN_KEEP)
    os.ftruncate(1, 0)
    os.write(1, b"[... earlier screen output cut ...]\n" + tail)


def check_steps(steps: int, chunk: int, growth: float = 1.0, largest: int | None = None) -> list[int]:
    """The steps (counted from the start of a run of ``steps`` steps) after
    which the kinetic energy is checked: a first chunk of ``chunk`` steps,
    each next one about ``growth`` times the last, rounded to a whole number
    of ``chunk`` steps (so every check is one of the constant schedule's),
    at most ``largest`` steps (None: no cap); the last check ends the run.

    A run of fewer steps that ends on one of these checks is checked at a
    prefix of the longer run's checks (the schedule does not depend on the
    run's length before its end), so it cannot fail where the longer run
    passes: what :meth:`fiberdt.liggghts.experiments.Experiment.bisect`
    relies on when it shortens runs."""
    if chunk < 1 or growth < 1.0 or (largest is not None and largest < chunk):
        raise ValueError(f"a check schedule needs chunk >= 1, growth >= 1 and largest >= chunk, got {chunk}, {growth}, {largest}")
    widest = math.inf if largest is None else chunk * (largest // chunk)
    checks, done, size = [], 0, float(chunk)
    while done < steps:
        whole = int(min(max(chunk, chunk * round(size / chunk)), widest))
        done = min(steps, done + whole)
        checks.append(done)
        size = min(max(size * growth, whole), widest)
    return checks


#: The compute of the vibration energy in a library built from source.
VIBRATION_COMPUTE = "fiberdt_vibration"


def _vibration_reader(lmp, request: dict):
    """A function of no arguments that returns the kinetic energy less each
    fiber's rigid motion now: the library's ``compute fiber/vibration``
    where it was built from source (``src/liggghts/styles``, a few us a
    read), else :class:`fiberdt.liggghts.energy.VibrationMeter` (the same
    arithmetic in Python, about 75 us a read) on the spheres' positions,
    velocities and spins gathered by atom ID. Both take each sphere's mass
    and radius from LIGGGHTS (``rmass``, ``radius``; the moment ``0.4 m (r
    r)``), so both give the same number to the last bit for any material
    (LIGGGHTS computes ``rmass`` in another order than
    :attr:`fiberdt.physics.material.Material.mass`)."""
    if lmp.has_project_styles:
        lmp.command(f"compute {VIBRATION_COMPUTE} all fiber/vibration")
        return lmp.scalar_sum(VIBRATION_COMPUTE)
    from .energy import VibrationMeter

    masses = [row[0] for row in lmp.gather("rmass", 1)]
    radii = [row[0] for row in lmp.gather("radius", 1)]
    meter = VibrationMeter.of_spheres(masses, radii, request["fibers"])
    position, velocity, omega = (lmp.gatherer(name) for name in ("x", "v", "omega"))

    def read() -> float:
        return meter(position(), velocity(), omega())

    return read


def _run_case(lmp, workdir: Path, request: dict) -> dict:
    start, cpu = time.perf_counter(), time.process_time()
    (workdir / request["data_name"]).write_text(request["data"])
    lmp.command("clear")
    for command in request["commands"]:
        lmp.command(command)
    # printed at the start and end of every chunk: the step number alone
    # (no temperature compute, one short line; thermo changes no state)
    lmp.command("thermo_style custom step")
    lmp.command("thermo 0")
    # the run's criterion (fiberdt.liggghts.energy): the energy that must
    # stay below the initial kinetic energy (the impact's) times 1 + tolerance
    # (its compute, if any, defined before the first run initialises it)
    kinetic = lmp.scalar_sum("ke", "rke")
    vibration = request.get("energy") == "vibration"
    energy_of = _vibration_reader(lmp, request) if vibration else kinetic
    lmp.command("run 0")
    initial = kinetic()
    measured = "vibration energy" if vibration else "kinetic energy"
    limit = initial * (1.0 + request["ke_tolerance"])
    checks = check_steps(int(request["steps"]), int(request["chunk"]), float(request.get("chunk_growth", 1.0)), request.get("chunk_max"))
    done, peak = 0, energy_of()  # the criterion's energy at the start (for vibration: none yet)
    verdict, reason = "stable", "stable"
    for number, check in enumerate(checks, start=1):
        lmp.command(f"run {check - done} pre no post no")
        done = check
        if number % TRIM_EVERY == 0:
            _trim_screen()
        energy = energy_of()
        if not math.isfinite(energy):
            verdict, reason = "unstable", f"kinetic energy not finite at step {done}"
            break
        peak = max(peak, energy)
        if energy > limit:
            verdict, reason = "unstable", f"{measured} {energy / initial:.6g} x initial kinetic energy at step {done}"
            break
    return {
        "verdict": verdict,
        "steps": done,
        "max_energy_ratio": peak / initial if initial > 0 else math.inf,
        "reason": reason,
        "wall_s": time.perf_counter() - start,
        "cpu_s": time.process_time() - cpu,
    }


def _child_main(workdir: str, parent: int) -> None:
    die_with_parent(parent)
    workdir_path = Path(workdir)
    workdir_path.mkdir(parents=True, exist_ok=True)
    os.chdir(workdir_path)
    responses = os.fdopen(os.dup(1), "w", buffering=1)
    screen_fd = os.open(SCREEN_FILE, os.O_RDWR | os.O_CREAT | os.O_TRUNC | os.O_APPEND, 0o644)
    os.dup2(screen_fd, 1)
    os.dup2(screen_fd, 2)
    # LIGGGHTS writes its screen (and its last words before MPI_Abort) with C
    # stdio: unbuffered, they reach the file even when the process dies.
    libc = ctypes.CDLL(None)
    libc.setvbuf.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_size_t]
    for stream in ("stdout", "stderr"):
        libc.setvbuf(ctypes.c_void_p.in_dll(libc, stream), None, 2, 0)  # _IONBF
    from .capi import Liggghts

    try:
        lmp = Liggghts("-log", "none")
    except (LiggghtsNotFound, LiggghtsUnavailable) as error:
        kind = "missing" if isinstance(error, LiggghtsNotFound) else "unavailable"
        responses.write(json.dumps({"ready": False, "kind": kind, "error": str(error)}) + "\n")
        return
    responses.write(json.dumps({"ready": True}) + "\n")
    for line in sys.stdin:
        request = json.loads(line)
        os.ftruncate(1, 0)
        responses.write(json.dumps(_run_case(lmp, workdir_path, request)) + "\n")


# --------------------------------------------------------------- the client


def classify_crash(error_line: str) -> str:
    """``unstable`` for a LIGGGHTS error that means a blown-up state, else ``error``."""
    return "unstable" if any(marker in error_line for marker in PHYSICS_ERRORS) else "error"


class Worker:
    """Client of one worker child; replaces the child whenever it dies.

    Parameters
    ----------
    workdir : path
        Where the child keeps its data file and screen.
    timeout : float
        Seconds one run may take before the child is killed (verdict ``timeout``).
    log : callable, optional
        Receives a line whenever a child is replaced.
    """

    def __init__(self, workdir: str | Path, *, timeout: float = 600.0, log=None) -> None:
        require_liggghts_binary()
        if not (math.isfinite(timeout) and timeout > 0):
            raise ValueError(f"the worker timeout must be a finite number of seconds > 0, got {timeout!r}")
        self.workdir = Path(workdir)
        self.timeout = timeout
        self.log = log
        self.restarts = 0
        self._process: subprocess.Popen | None = None

    @property
    def pid(self) -> int | None:
        """Process id of the current child, if one runs."""
        return self._process.pid if self._process else None

    def _start(self) -> None:
        self.workdir.mkdir(parents=True, exist_ok=True)
        self._process = subprocess.Popen(
            [sys.executable, "-m", "fiberdt.liggghts.worker", str(self.workdir), str(os.getpid())],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            bufsize=1,
            env=liggghts_environment(),
        )
        status, line = self._read_line(60.0)
        ready = json.loads(line) if status == "line" else {"ready": False}
        if not ready.get("ready"):
            detail = ready.get("error") or self._last_error() or self._exit_status(self._reap())
            process, self._process = self._process, None
            if process.poll() is None:
                process.kill()
                process.wait()
            if ready.get("kind") == "missing":
                raise LiggghtsNotFound(f"the LIGGGHTS worker did not start: {detail}")
            raise LiggghtsUnavailable(f"the LIGGGHTS worker did not start: {detail}")

    def _read_line(self, timeout: float) -> tuple[str, str]:
        """``("line", text)``, ``("eof", "")`` when the child closed its end,
        or ``("timeout", "")``."""
        assert self._process is not None
        assert self._process.stdout is not None
        ready, _, _ = select.select([self._process.stdout], [], [], timeout)
        if not ready:
            return "timeout", ""
        line = self._process.stdout.readline()
        return ("line", line) if line else ("eof", "")

    def _last_error(self) -> str:
        """The last ``ERROR`` line of the screen, else its last line that is
        not LIGGGHTS' thermo output (a Python error of the child, say)."""
        screen = self.workdir / SCREEN_FILE
        try:
            lines = [line.strip() for line in screen.read_text(errors="replace").splitlines() if line.strip()]
        except OSError:
            return ""
        errors = [line for line in lines if line.startswith("ERROR")]
        if errors:
            return errors[-1]
        if lines and not lines[-1][0].isdigit() and not lines[-1].startswith(("Loop time", "Step")):
            return lines[-1]
        return ""

    def _reap(self, wait: float = 10.0) -> int | None:
        """Exit code of a child that closed its pipe (it may take a moment to exit)."""
        try:
            return self._process.wait(timeout=wait)
        except subprocess.TimeoutExpired:
            return None

    @staticmethod
    def _exit_status(code: int | None) -> str:
        if code is None:
            return "still running"
        if code < 0:
            return f"killed by signal {signal.Signals(-code).name}"
        return f"exit status {code}"

    def _discard(self, what: str, code: int | None) -> str:
        """The child is dead or hung: make sure it is gone, say why."""
        process, self._process = self._process, None
        self.restarts += 1
        if process.poll() is None:
            process.kill()
            process.wait()
        detail = self._last_error()
        message = f"LIGGGHTS worker {what} ({self._exit_status(code)})" + (f": {detail}" if detail else "")
        if self.log:
            self.log(f"worker replaced: {message}")
        return message

    def run(self, request: dict) -> RunResult:
        """One run of a case (a :func:`.deck.run_request`); never raises for
        what happens inside LIGGGHTS, which the verdict reports."""
        if self._process is None or self._process.poll() is not None:
            if self._process is not None:
                self._discard("had died", self._process.poll())
            self._start()
        start = time.perf_counter()
        try:
            self._process.stdin.write(json.dumps(request) + "\n")
            self._process.stdin.flush()
        except BrokenPipeError:
            pass
        status, line = self._read_line(self.timeout)
        if status == "line":
            return RunResult(**json.loads(line))
        wall = time.perf_counter() - start
        if status == "timeout":
            message = self._discard(f"timed out after {self.timeout:g} s", None)
            return RunResult("timeout", 0, math.nan, message, wall)
        error_line = self._last_error()
        message = self._discard("died", self._reap())
        return RunResult(classify_crash(error_line), 0, math.nan, message, wall)

    def close(self) -> None:
        """End the child (politely, then by force)."""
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


if __name__ == "__main__":
    _child_main(sys.argv[1], int(sys.argv[2]))
