"""ctypes binding of the LIGGGHTS (LAMMPS) C library interface.

Any LIGGGHTS error ends the host process (MPI_Abort) without an exception,
so this is only ever loaded inside a worker process (:mod:`.worker`). The
environment that process needs (no SLURM or PMI variables, which make Open
MPI abort ``MPI_Init`` outside ``srun``'s PMI) is built here too, for the
worker and for the ``liggghts`` program alike.
"""

from __future__ import annotations

import ctypes
import os
import shutil
import subprocess
from pathlib import Path

LIBRARY_NAMES = ("libliggghts.so.3", "libliggghts.so")
#: Names another library file to load instead (e.g. the build of
#: ``src/liggghts/build.sh``, whose path ``build.sh --print-library`` prints).
LIBRARY_VARIABLE = "FIBERDT_LIGGGHTS_LIBRARY"
INSTALL_HINT = "install it with: sudo apt-get install -y --no-install-recommends liggghts (or run `make setup`)"

#: Variables of a batch system or MPI launcher that make Open MPI believe it
#: was started by ``srun``/``mpirun``; a LIGGGHTS singleton must not see them.
LAUNCHER_PREFIXES = ("SLURM_", "PMIX_", "PMI_", "OMPI_COMM_WORLD_", "OMPI_MCA_orte_", "OMPI_MCA_ess_base_")


#: The checkout's build script (absent where the package is installed
#: without its repository).
BUILD_SCRIPT = Path(__file__).resolve().parents[2] / "liggghts" / "build.sh"


def source_built_library() -> str | None:
    """The library ``src/liggghts/build.sh`` built from this checkout's
    sources (its cache), or None where there is no such build or checkout."""
    if not BUILD_SCRIPT.is_file():
        return None
    try:
        found = subprocess.run([str(BUILD_SCRIPT), "--print-library"], capture_output=True, text=True, timeout=120, check=False)
    except (OSError, subprocess.TimeoutExpired):
        return None
    path = found.stdout.strip()
    return path if found.returncode == 0 and path and Path(path).is_file() else None


class LiggghtsNotFound(RuntimeError):
    """LIGGGHTS (program or library) is not installed."""


class LiggghtsUnavailable(RuntimeError):
    """LIGGGHTS is installed but cannot start; the message is its own."""


def liggghts_environment(base: dict[str, str] | None = None) -> dict[str, str]:
    """The environment of a LIGGGHTS process: ``base`` (default: this
    process's) without launcher variables, as an isolated single-thread MPI
    singleton (``OMPI_MCA_ess_singleton_isolated=1``, ``OMP_NUM_THREADS=1``)."""
    base = dict(os.environ if base is None else base)
    env = {k: v for k, v in base.items() if not k.startswith(LAUNCHER_PREFIXES)}
    env.update(OMPI_MCA_ess_singleton_isolated="1", OMP_NUM_THREADS="1")
    return env


def require_liggghts_binary() -> str:
    """Path of the ``liggghts`` program; :class:`LiggghtsNotFound` with the install hint."""
    path = shutil.which("liggghts")
    if path is None:
        raise LiggghtsNotFound(f"the liggghts program is not on PATH; {INSTALL_HINT}")
    return path


def load_library(library: str | None = None) -> ctypes.CDLL:
    """Load ``libliggghts`` and declare the C API calls this package uses:
    the file ``library`` if given, else the one :data:`LIBRARY_VARIABLE`
    names, else Debian's (:data:`LIBRARY_NAMES`).

    Raises
    ------
    LiggghtsNotFound
        No library file of that name exists (with the install hint).
    LiggghtsUnavailable
        A library exists but the loader refused it (its message).
    """
    chosen = library or os.environ.get(LIBRARY_VARIABLE)
    errors = []
    for name in (chosen,) if chosen else LIBRARY_NAMES:
        try:
            lib = ctypes.CDLL(name, mode=ctypes.RTLD_GLOBAL)
            break
        except OSError as error:
            errors.append(str(error))
    else:
        detail = "; ".join(errors)
        if all("No such file or directory" in e for e in errors):
            hint = "build it with `make setup` (src/liggghts/build.sh)" if chosen else INSTALL_HINT
            raise LiggghtsNotFound(f"cannot load the LIGGGHTS library ({detail}); {hint}")
        raise LiggghtsUnavailable(f"cannot load the LIGGGHTS library: {detail}")
    lib.lammps_open_no_mpi.argtypes = [ctypes.c_int, ctypes.POINTER(ctypes.c_char_p), ctypes.POINTER(ctypes.c_void_p)]
    lib.lammps_open_no_mpi.restype = None
    lib.lammps_command.argtypes = [ctypes.c_void_p, ctypes.c_char_p]
    lib.lammps_command.restype = ctypes.c_char_p
    lib.lammps_extract_compute.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_int]
    lib.lammps_extract_compute.restype = ctypes.c_void_p
    lib.lammps_close.argtypes = [ctypes.c_void_p]
    lib.lammps_close.restype = None
    lib.lammps_get_natoms.argtypes = [ctypes.c_void_p]
    lib.lammps_get_natoms.restype = ctypes.c_int
    lib.lammps_gather_atoms.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_int, ctypes.c_void_p]
    lib.lammps_gather_atoms.restype = None
    return lib


def project_styles(lib: ctypes.CDLL) -> bool:
    """Whether the loaded library holds this project's styles (its
    ``fiberdt_styles`` symbol, in ``src/liggghts/styles``)."""
    return hasattr(lib, "fiberdt_styles")


class Liggghts:
    """One LIGGGHTS instance, reused across cases with ``clear``."""

    def __init__(self, *args: str, library: str | None = None) -> None:
        self._lib = load_library(library)
        argv_list = [b"liggghts", *(a.encode() for a in args)]
        argv = (ctypes.c_char_p * len(argv_list))(*argv_list)
        self._handle = ctypes.c_void_p()
        self._lib.lammps_open_no_mpi(len(argv_list), argv, ctypes.byref(self._handle))

    def command(self, text: str) -> None:
        """Run one input-script command."""
        self._lib.lammps_command(self._handle, text.encode())

    @property
    def has_project_styles(self) -> bool:
        """Whether the library was built from source with this project's
        styles (``src/liggghts/styles``: ``bond_style fiber``, ``compute
        fiber/vibration``); Debian's has none of them. Asked through the
        library's ``fiberdt_styles`` symbol, since a LIGGGHTS command with
        an unknown style would end the process."""
        return project_styles(self._lib)

    def compute_scalar(self, compute_id: str) -> float:
        """The global scalar of compute ``compute_id``."""
        pointer = self._lib.lammps_extract_compute(self._handle, compute_id.encode(), 0, 0)
        if not pointer:
            raise RuntimeError(f"LIGGGHTS has no global scalar compute {compute_id!r}")
        return ctypes.cast(pointer, ctypes.POINTER(ctypes.c_double))[0]

    def gather(self, name: str, count: int = 3) -> list[list[float]]:
        """Per-atom values ``name`` (``x``, ``v``, ``omega``, ``f``,
        ``torque``, ...; ``count`` doubles each), in the order of the atom IDs."""
        natoms = self._lib.lammps_get_natoms(self._handle)
        values = (ctypes.c_double * (count * natoms))()
        self._lib.lammps_gather_atoms(self._handle, name.encode(), 1, count, values)
        return [list(values[count * i : count * (i + 1)]) for i in range(natoms)]

    def gatherer(self, name: str, count: int = 3):
        """A function of no arguments that gathers the per-atom values
        ``name`` (as :meth:`gather`) into one buffer it reuses and returns it
        as an ``(atoms, count)`` numpy view: a read per energy check without
        building Python lists (the buffer is overwritten by the next call)."""
        import numpy as np

        natoms = self._lib.lammps_get_natoms(self._handle)
        values = (ctypes.c_double * (count * natoms))()
        view = np.frombuffer(values, dtype=float).reshape(natoms, count)
        gather, handle, key = self._lib.lammps_gather_atoms, self._handle, name.encode()

        def read():
            gather(handle, key, 1, count, values)
            return view

        return read

    def scalar_sum(self, *compute_ids: str):
        """A function of no arguments that returns the sum of the global
        scalars of ``compute_ids`` now: the ids encoded and the C call bound
        once, so a read per energy check costs a few Python steps (the same
        values as :meth:`compute_scalar`)."""
        extract, handle = self._lib.lammps_extract_compute, self._handle
        ids = [compute_id.encode() for compute_id in compute_ids]
        as_double, cast = ctypes.POINTER(ctypes.c_double), ctypes.cast

        def read() -> float:
            total = 0.0
            for compute_id in ids:
                pointer = extract(handle, compute_id, 0, 0)
                if not pointer:
                    raise RuntimeError(f"LIGGGHTS has no global scalar compute {compute_id.decode()!r}")
                total += cast(pointer, as_double)[0]
            return total

        return read

    def close(self) -> None:
        """Free the instance."""
        if self._handle:
            self._lib.lammps_close(self._handle)
            self._handle = ctypes.c_void_p()
