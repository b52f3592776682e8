"""Rule liggghts_snapshot: run one collision in the LIGGGHTS worker,
dumping positions, for the picture of the fibers at start and impact; and
write the same case as a deck a user can run by hand."""

import shutil
from pathlib import Path

import yaml

from fiberdt.liggghts.deck import Case, write_case
from fiberdt.liggghts.dump import DUMP_FILE
from fiberdt.liggghts.experiments import excited_families, predicted_step, snapshot
from fiberdt.liggghts.worker import Worker, die_with_parent
from fiberdt.physics.amplification import load_maps
from fiberdt.physics.material import Material
from fiberdt.study.atomic import atomic_path, write_text
from fiberdt.study.scratch import scratch_directory
from fiberdt.study.settings import FiberSetup
from fiberdt.workflow.logs import log_to

die_with_parent()
log = log_to(snakemake.log[0])
params = snakemake.params
setup = FiberSetup.from_params(params.setup)
fiber = setup.fiber(Material(**params.material), params.youngs_modulus, 0.0, params.damping_mass)
case = Case.of(setup, fiber, params.velocity, params.geometry)
# well inside the stable range: the figure shows a collision, not an instability
fraction = 0.1
# the prediction the DOE bisects from: this case's families, the setup's bond
dt = fraction * predicted_step(load_maps(snakemake.input.maps), fiber, excited_families(case), setup.model, setup.bond)[0]
steps, every = 100 * setup.spheres, 5
with (
    scratch_directory(snakemake.resources.tmpdir, snakemake.output.dump) as workdir,
    Worker(workdir, timeout=params.timeout, log=log.warning) as worker,
):
    result = snapshot(worker, case, dt, steps, every=every, chunk=params.chunk)
    log.info("E = %g Pa, v = %g m/s, dt = %g s: %d steps, %s", params.youngs_modulus, params.velocity, dt, result.steps, result.reason)
    with atomic_path(snakemake.output.dump) as tmp:
        shutil.copyfile(workdir / DUMP_FILE, tmp)
script = write_case(case, Path(snakemake.output.deck).parent, dt, steps, thermo_every=100, dump_every=every)
log.info("the same case as a deck: %s", script)
meta = {
    "dt": dt,
    "dt_over_predicted": fraction,
    "geometry": case.geometry,
    "youngs_modulus": params.youngs_modulus,
    "velocity": params.velocity,
    "beta": 0.0,
}
write_text(snakemake.output.meta, yaml.safe_dump(meta, sort_keys=True))
