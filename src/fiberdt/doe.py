"""The eigenvalue design of experiments: full factorial E x beta for one
scheme, particle count and damping convention (SPEC.md section 6)."""

from __future__ import annotations

import itertools

import pandas as pd

from .amplification import AmplificationMaps
from .chain import Chain
from .material import Material, dashpot_mass_ratio
from .reference_steps import guo_step, hertz_step, rayleigh_step
from .stability import DenseSolver, chain_critical_omega_dt

EIGEN_COLUMNS = [
    "youngs_modulus",
    "beta",
    "dt_crit",
    "dt_guo",
    "dt_rayleigh",
    "dt_hertz",
    "dt_ratio",
    "scheme",
    "n_particles",
    "damping_mass",
    "solver",
]


def eigen_doe(
    maps: AmplificationMaps,
    material: Material,
    n_particles: int,
    damping_mass: str,
    youngs_moduli,
    betas,
    *,
    hertz_velocity: float,
    solver: str = "modal",
) -> pd.DataFrame:
    """One row per (E, beta): the critical step and the reference steps."""
    damping_scale = {b: b * dashpot_mass_ratio(damping_mass) ** 0.5 for b in betas}
    if solver == "modal":
        # w dt_c depends on beta and N only (zeta_k does not involve E): one
        # modal solve per beta serves every E.
        omega_dt = {b: chain_critical_omega_dt(maps, n_particles, damping_scale[b]) for b in betas}
    elif solver != "dense":
        raise ValueError(f"unknown solver {solver!r}; known solvers: modal, dense")
    rows = []
    for youngs_modulus, beta in itertools.product(youngs_moduli, betas):
        w = material.bond_frequency(youngs_modulus)
        if solver == "modal":
            dt_crit = omega_dt[beta] / w
        else:
            chain = Chain(n_particles, w, beta, damping_mass)
            dt_crit = DenseSolver(maps, chain.stiffness_matrix(), chain.damping_matrix()).critical_time_step()
        dt_guo = guo_step(material, youngs_modulus)
        rows.append(
            {
                "youngs_modulus": float(youngs_modulus),
                "beta": float(beta),
                "dt_crit": dt_crit,
                "dt_guo": dt_guo,
                "dt_rayleigh": rayleigh_step(material, youngs_modulus),
                "dt_hertz": hertz_step(material, youngs_modulus, hertz_velocity),
                "dt_ratio": dt_crit / dt_guo,
                "scheme": maps.scheme,
                "n_particles": int(n_particles),
                "damping_mass": damping_mass,
                "solver": solver,
            }
        )
    return pd.DataFrame(rows, columns=EIGEN_COLUMNS)
