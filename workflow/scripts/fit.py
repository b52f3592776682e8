"""Rule fit: both alpha fits of one DOE (an eigen case or the LIGGGHTS DOE
of one damping convention)."""

import pandas as pd

from fiberdt.io import write_csv
from fiberdt.logs import log_to
from fiberdt.regression import alpha_rows, fit_alpha, residual_table

log = log_to(snakemake.log[0])
wc = snakemake.wildcards
doe = pd.read_csv(snakemake.input.doe)
doe = doe[doe.damping_mass == wc.damping_mass].reset_index(drop=True)
fits = fit_alpha(doe.beta, doe.dt_ratio, snakemake.params.confidence)
table = alpha_rows(
    fits,
    method=wc.method,
    scheme=wc.scheme,
    n_particles=int(wc.n),
    damping_mass=wc.damping_mass,
)
for f in fits:
    log.info(
        "%s: alpha = %.6g +- %.3g (n = %d, excluded %d)",
        f.fit,
        f.alpha,
        f.se,
        f.n_points,
        f.n_excluded,
    )
residuals = residual_table(doe.beta, doe.dt_ratio, fits)
for i, factor in enumerate(c for c in ("youngs_modulus", "velocity") if c in doe):
    residuals.insert(1 + i, factor, pd.concat([doe[factor]] * len(fits), ignore_index=True))
write_csv(snakemake.output.alpha, table)
write_csv(snakemake.output.residuals, residuals)
