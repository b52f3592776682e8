"""ctypes binding of the LIGGGHTS (LAMMPS) C library interface.

Any LIGGGHTS error ends the host process (MPI_Abort) without an exception,
so this is only ever loaded inside a worker process (:mod:`.worker`)."""

from __future__ import annotations

import ctypes
import shutil

LIBRARY_NAMES = ("libliggghts.so.3", "libliggghts.so")
INSTALL_HINT = "install it with: sudo apt-get install -y --no-install-recommends liggghts (or run `make setup`)"


class LiggghtsNotFound(RuntimeError):
    pass


def require_liggghts_binary() -> str:
    path = shutil.which("liggghts")
    if path is None:
        raise LiggghtsNotFound(f"the liggghts program is not on PATH; {INSTALL_HINT}")
    return path


def load_library() -> ctypes.CDLL:
    errors = []
    for name in LIBRARY_NAMES:
        try:
            lib = ctypes.CDLL(name, mode=ctypes.RTLD_GLOBAL)
            break
        except OSError as error:
            errors.append(str(error))
    else:
        raise LiggghtsNotFound(f"cannot load the LIGGGHTS library ({'; '.join(errors)}); {INSTALL_HINT}")
    lib.lammps_open_no_mpi.argtypes = [ctypes.c_int, ctypes.POINTER(ctypes.c_char_p), ctypes.POINTER(ctypes.c_void_p)]
    lib.lammps_open_no_mpi.restype = None
    lib.lammps_command.argtypes = [ctypes.c_void_p, ctypes.c_char_p]
    lib.lammps_command.restype = ctypes.c_char_p
    lib.lammps_extract_compute.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_int]
    lib.lammps_extract_compute.restype = ctypes.c_void_p
    lib.lammps_close.argtypes = [ctypes.c_void_p]
    lib.lammps_close.restype = None
    return lib


class Liggghts:
    """One LIGGGHTS instance, reused across cases with ``clear``."""

    def __init__(self, *args: str) -> None:
        self._lib = load_library()
        argv_list = [b"liggghts", *(a.encode() for a in args)]
        argv = (ctypes.c_char_p * len(argv_list))(*argv_list)
        self._handle = ctypes.c_void_p()
        self._lib.lammps_open_no_mpi(len(argv_list), argv, ctypes.byref(self._handle))

    def command(self, text: str) -> None:
        self._lib.lammps_command(self._handle, text.encode())

    def compute_scalar(self, compute_id: str) -> float:
        pointer = self._lib.lammps_extract_compute(self._handle, compute_id.encode(), 0, 0)
        if not pointer:
            raise RuntimeError(f"LIGGGHTS has no global scalar compute {compute_id!r}")
        return ctypes.cast(pointer, ctypes.POINTER(ctypes.c_double))[0]

    def close(self) -> None:
        if self._handle:
            self._lib.lammps_close(self._handle)
            self._handle = ctypes.c_void_p()
