"""Banded matrices of a straight fiber: a bond couples the degrees of
freedom of two neighbouring spheres only, so every assembled matrix has a
narrow band (docs/method.md, section 9).

:class:`Banded` is symmetric, in LAPACK's upper band storage (the form
``dpbtrf`` factors); :class:`GeneralBanded` is not symmetric, in the
storage of ``dgbtrf``. The damping matrix of the author's fork is of the
second kind: its shear dashpot pushes the spheres but puts no moment on
them (docs/method.md, section 10).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Up to this order the symmetric factor and solve run on the dense matrix
#: through numpy's LAPACK: as quick at this size, and a ``fiberdt timestep``
#: of a short fiber then never imports ``scipy.linalg`` (0.2 s of its 0.6 s).
DENSE_ORDER = 128


@dataclass(frozen=True)
class Banded:
    """A symmetric banded matrix in LAPACK's upper band storage:
    ``band[bandwidth + i - j, j] = A[i, j]`` for ``i <= j``."""

    band: np.ndarray

    @property
    def bandwidth(self) -> int:
        """Number of diagonals above the main one."""
        return self.band.shape[0] - 1

    @property
    def size(self) -> int:
        """Order of the matrix."""
        return self.band.shape[1]

    def dense(self) -> np.ndarray:
        """The full matrix (small systems only)."""
        n, w = self.size, self.bandwidth
        matrix = np.zeros((n, n))
        for offset in range(w + 1):
            diagonal = self.band[w - offset, offset:]
            matrix += np.diag(diagonal, offset)
            if offset:
                matrix += np.diag(diagonal, -offset)
        return matrix

    def scaled(self, scale: np.ndarray) -> Banded:
        """``D A D`` with ``D = diag(scale)``."""
        n, w = self.size, self.bandwidth
        band = self.band.copy()
        for offset in range(w + 1):
            band[w - offset, offset:] *= scale[: n - offset] * scale[offset:]
        return Banded(band)

    def positive_definite(self) -> bool:
        """Whether the matrix has a Cholesky factor (LAPACK's ``dpbtrf`` on
        the band, O(N); ``dpotrf`` on the dense matrix up to :data:`DENSE_ORDER`)."""
        if self.size <= DENSE_ORDER:
            try:
                np.linalg.cholesky(self.dense())
            except np.linalg.LinAlgError:
                return False
            return True
        from scipy.linalg.lapack import dpbtrf

        return dpbtrf(self.band, lower=0)[1] == 0

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """``A^-1 rhs`` for a positive definite ``A``."""
        if self.size <= DENSE_ORDER:
            return np.linalg.solve(self.dense(), rhs)
        from scipy.linalg import solveh_banded

        return solveh_banded(self.band, rhs)

    def matvec(self, vector: np.ndarray) -> np.ndarray:
        """``A vector``, diagonal by diagonal (O(N w))."""
        n, w = self.size, self.bandwidth
        product = self.band[w] * vector
        for offset in range(1, w + 1):
            diagonal = self.band[w - offset, offset:]  # A[j - offset, j]
            product[: n - offset] += diagonal * vector[offset:]
            product[offset:] += diagonal * vector[: n - offset]
        return product

    def combined(self, other: Banded, a: float, b: float) -> Banded:
        """``a self + b other``."""
        return Banded(a * self.band + b * other.band)

    def gershgorin(self) -> float:
        """An upper bound of the largest eigenvalue: the largest absolute row sum."""
        n, w = self.size, self.bandwidth
        rows = np.zeros(n)
        for offset in range(w + 1):
            values = np.abs(self.band[w - offset, offset:])
            rows[: n - offset] += values
            if offset:
                rows[offset:] += values
        return float(rows.max()) if n else 0.0

    def sparse(self):
        """The matrix in scipy's compressed sparse column form."""
        return GeneralBanded.of_symmetric(self).sparse()

    @property
    def is_symmetric(self) -> bool:
        """Always: the storage holds the upper half only."""
        return True

    def any_nonzero(self) -> bool:
        """Whether any entry is non-zero."""
        return bool(np.any(self.band))


@dataclass(frozen=True)
class GeneralBanded:
    """A square banded matrix, not necessarily symmetric, with ``bandwidth``
    diagonals on each side of the main one: ``band[bandwidth + i - j, j] =
    A[i, j]`` for ``|i - j| <= bandwidth`` (LAPACK's ``dgbtrf`` layout
    without the rows it reserves for fill-in)."""

    band: np.ndarray

    @property
    def bandwidth(self) -> int:
        """Number of diagonals above (and below) the main one."""
        return (self.band.shape[0] - 1) // 2

    @property
    def size(self) -> int:
        """Order of the matrix."""
        return self.band.shape[1]

    @classmethod
    def of_symmetric(cls, matrix: Banded) -> GeneralBanded:
        """The same symmetric matrix in general band storage."""
        n, w = matrix.size, matrix.bandwidth
        band = np.zeros((2 * w + 1, n))
        for offset in range(w + 1):
            diagonal = matrix.band[w - offset, offset:]
            band[w - offset, offset:] = diagonal  # above the main diagonal: A[j - offset, j]
            band[w + offset, : n - offset] = diagonal  # below: A[j + offset, j]
        return cls(band)

    def dense(self) -> np.ndarray:
        """The full matrix (small systems only)."""
        n, w = self.size, self.bandwidth
        matrix = np.zeros((n, n))
        for offset in range(-w, w + 1):
            # row w - offset holds A[j - offset, j]: the diagonal `offset` above the main one
            if offset >= 0:
                matrix += np.diag(self.band[w - offset, offset:], offset)
            else:
                matrix += np.diag(self.band[w - offset, : n + offset], offset)
        return matrix

    def scaled(self, scale: np.ndarray) -> GeneralBanded:
        """``D A D`` with ``D = diag(scale)``."""
        n, w = self.size, self.bandwidth
        band = self.band.copy()
        rows = np.arange(n)
        for r in range(2 * w + 1):
            i = rows + r - w  # band[r, j] = A[j + r - w, j]
            inside = (i >= 0) & (i < n)
            band[r, inside] *= scale[i[inside]] * scale[rows[inside]]
        return GeneralBanded(band)

    def symmetric_part(self) -> Banded:
        """``(A + A^T) / 2`` in symmetric band storage."""
        n, w = self.size, self.bandwidth
        band = np.zeros((w + 1, n))
        for offset in range(w + 1):
            above = self.band[w - offset, offset:]  # A[j - offset, j], j >= offset
            below = self.band[w + offset, : n - offset]  # A[j + offset, j] = A^T[j, j + offset]
            band[w - offset, offset:] = 0.5 * (above + below)
        return Banded(band)

    def upper(self) -> Banded:
        """The symmetric matrix with this one's upper triangle."""
        w = self.bandwidth
        return Banded(self.band[: w + 1].copy())

    def sparse(self):
        """The matrix in scipy's compressed sparse column form."""
        from scipy.sparse import dia_matrix

        n, w = self.size, self.bandwidth
        # dia_matrix: data[k, j] = A[j - offsets[k], j]; band row r holds A[j + r - w, j]
        offsets = np.arange(w, -w - 1, -1)
        return dia_matrix((self.band, offsets), shape=(n, n)).tocsc()

    @property
    def is_symmetric(self) -> bool:
        """Whether the stored matrix equals its transpose (to round-off)."""
        n, w = self.size, self.bandwidth
        scale = float(np.abs(self.band).max()) if self.band.size else 0.0
        for offset in range(1, w + 1):
            if not np.allclose(self.band[w - offset, offset:], self.band[w + offset, : n - offset], rtol=0, atol=1e-14 * scale):
                return False
        return True

    def any_nonzero(self) -> bool:
        """Whether any entry is non-zero."""
        return bool(np.any(self.band))

    def gershgorin(self) -> float:
        """An upper bound of every eigenvalue's modulus: the largest absolute row sum."""
        return float(np.abs(self.dense_rows()).max()) if self.size else 0.0

    def dense_rows(self) -> np.ndarray:
        """The absolute row sums, without forming the matrix."""
        n, w = self.size, self.bandwidth
        sums = np.zeros(n)
        cols = np.arange(n)
        for r in range(2 * w + 1):
            i = cols + r - w
            inside = (i >= 0) & (i < n)
            np.add.at(sums, i[inside], np.abs(self.band[r, inside]))
        return sums
