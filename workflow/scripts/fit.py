"""Rule fit: both alpha fits, against both reference steps, of every DOE of
one method and system (model, geometry), per damping convention, scheme and
particle count: one alpha and one residual table per convention."""

import pandas as pd

from fiberdt.study.atomic import write_csv
from fiberdt.study.grid import TableError, check_grid, read_table
from fiberdt.study.regression import fit_doe
from fiberdt.workflow.logs import log_to

log = log_to(snakemake.log[0])
wc = snakemake.wildcards
params = snakemake.params
# params.does: each damping convention's DOE tables, in the order of the outputs
for (damping_mass, does), alpha_path, residual_path in zip(
    params.does.items(), snakemake.output.alpha, snakemake.output.residuals, strict=True
):
    tables, residuals = [], []
    for path in does:
        try:
            doe = read_table(path, ["youngs_modulus", "beta", "dt_crit", "dt_guo", "damping_mass", *params.grid])
            doe = doe[doe.damping_mass == damping_mass]
            if params.per_geometry:  # a LIGGGHTS method: one DOE table, a system per geometry
                doe = doe[doe.geometry == wc.system].assign(scheme="vv", n_particles=params.liggghts_particles)
            check_grid(doe, f"{path} ({wc.system}, {damping_mass})", params.grid)
        except TableError as error:
            raise SystemExit(f"error: {error}") from None
        table, residual = fit_doe(
            doe,
            method=params.fitted_as,
            system=wc.system,
            damping_mass=damping_mass,
            confidence=params.confidence,
            resolution=params.resolution,
        )
        for _, row in table[table.fit == "linearized"].iterrows():
            log.info(
                "%s %s N=%s %s: alpha = %.6g (n = %d)",
                damping_mass,
                row.scheme,
                row.n_particles,
                row.reference_step,
                row.alpha,
                row.n_points,
            )
            if not row.identifiable:
                log.warning(
                    "%s %s N=%s %s: alpha not identifiable (signal %.3g x the noise)",
                    damping_mass,
                    row.scheme,
                    row.n_particles,
                    row.reference_step,
                    row.signal_to_noise,
                )
        tables.append(table)
        residuals.append(residual)
    write_csv(alpha_path, pd.concat(tables, ignore_index=True))
    write_csv(residual_path, pd.concat(residuals, ignore_index=True))
