"""Rule liggghts_validation: one straight chain in LIGGGHTS against the
library's exact vv step, for a few beta and every damping convention."""

import tempfile
from dataclasses import replace

import pandas as pd

from fiberdt.amplification import load_maps
from fiberdt.config import material
from fiberdt.io import write_csv
from fiberdt.liggghts.doe import chain_validation, settings_from_config
from fiberdt.liggghts.worker import Worker
from fiberdt.logs import log_to

log = log_to(snakemake.log[0])
study = snakemake.params.config
validation = study["liggghts"]["validation"]
setup, settings = settings_from_config(study)
settings = replace(settings, steps=validation["steps"])
maps = load_maps(snakemake.input.maps)
with tempfile.TemporaryDirectory(prefix="liggghts-worker-") as workdir:
    with Worker(workdir, timeout=study["liggghts"]["timeout"], log=log.warning) as worker:
        frame = pd.concat(
            [
                chain_validation(
                    worker,
                    maps,
                    material(study),
                    setup,
                    settings,
                    damping_mass,
                    validation["youngs_modulus"],
                    validation["betas"],
                    validation["perturbation"],
                    progress=log.info,
                )
                for damping_mass in snakemake.params.damping_masses
            ],
            ignore_index=True,
        )
write_csv(snakemake.output[0], frame)
