"""Rule liggghts_shard: bisect the critical step of every DOE point of one
shard through one long-lived LIGGGHTS worker; a progress line per point."""

import tempfile

from fiberdt.amplification import load_maps
from fiberdt.config import levels, material
from fiberdt.io import write_csv
from fiberdt.liggghts.doe import doe_points, run_points, settings_from_config, shard_points
from fiberdt.liggghts.worker import Worker
from fiberdt.logs import log_to

log = log_to(snakemake.log[0])
study = snakemake.params.config
setup, settings = settings_from_config(study)
points = doe_points(
    levels(study["doe"]["youngs_modulus"]),
    levels(study["doe"]["damping"]),
    study["liggghts"]["velocities"],
)
shard = shard_points(points, int(snakemake.wildcards.shard), int(snakemake.wildcards.shards))
log.info("shard %s of %s: %d points", snakemake.wildcards.shard, snakemake.wildcards.shards, len(shard))
with tempfile.TemporaryDirectory(prefix="liggghts-worker-") as workdir:
    with Worker(workdir, timeout=study["liggghts"]["timeout"], log=log.warning) as worker:
        frame = run_points(
            worker,
            load_maps(snakemake.input.maps),
            material(study),
            setup,
            settings,
            snakemake.wildcards.damping_mass,
            shard,
            progress=log.info,
        )
log.info("done: %d runs, %d steps, %d worker restarts", frame.runs.sum(), frame.steps.sum(), frame.worker_restarts.sum())
write_csv(snakemake.output[0], frame)
