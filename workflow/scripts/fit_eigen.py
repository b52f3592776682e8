"""Rule fit_eigen: both alpha fits of one eigen DOE."""

import pandas as pd

from fiberdt.io import write_csv
from fiberdt.logs import log_to
from fiberdt.regression import alpha_rows, fit_alpha, residual_table

log = log_to(snakemake.log[0])
doe = pd.read_csv(snakemake.input.doe)
fits = fit_alpha(doe.beta, doe.dt_ratio, snakemake.params.confidence)
wc = snakemake.wildcards
table = alpha_rows(fits, method="eigen", scheme=wc.scheme, n_particles=int(wc.n), damping_mass=wc.damping_mass)
for f in fits:
    log.info("%s: alpha = %.6g +- %.3g (n = %d, excluded %d)", f.fit, f.alpha, f.se, f.n_points, f.n_excluded)
residuals = residual_table(doe.beta, doe.dt_ratio, fits)
residuals.insert(1, "youngs_modulus", pd.concat([doe.youngs_modulus] * len(fits), ignore_index=True))
write_csv(snakemake.output.alpha, table)
write_csv(snakemake.output.residuals, residuals)
