"""Rule liggghts_snapshot: run one collision with the liggghts program,
dumping positions, for the picture of the fibers at start and impact."""

import os
import subprocess

from fiberdt.amplification import load_maps
from fiberdt.config import levels, material
from fiberdt.liggghts.deck import write_case
from fiberdt.liggghts.doe import predicted_step, settings_from_config
from fiberdt.liggghts.library import require_liggghts_binary
from fiberdt.logs import log_to

log = log_to(snakemake.log[0])
study = snakemake.params.config
setup, _ = settings_from_config(study)
mat = material(study)
youngs_modulus = float(levels(study["doe"]["youngs_modulus"])[0])
velocity = float(max(study["liggghts"]["velocities"]))
damping_mass = snakemake.params.damping_mass
case = setup.case(mat, youngs_modulus, 0.0, damping_mass, velocity)
dt = 0.1 * predicted_step(load_maps(snakemake.input.maps), mat, youngs_modulus, 0.0, damping_mass, setup.spheres)
directory = os.path.dirname(snakemake.output.dump)
script = write_case(case, directory, dt, 100 * setup.spheres, thermo_every=100, dump_every=5)
log.info("E = %g Pa, v = %g m/s, dt = %g s: %s", youngs_modulus, velocity, dt, script)
result = subprocess.run(
    [require_liggghts_binary(), "-in", script.name, "-log", "none"],
    cwd=directory,
    capture_output=True,
    text=True,
    env=dict(os.environ, OMPI_MCA_ess_singleton_isolated="1"),
)
log.info(result.stdout[-3000:])
if result.returncode != 0:
    raise SystemExit(f"liggghts failed on {script}: exit status {result.returncode}")
with open(snakemake.output.meta, "w") as meta:
    meta.write(f"dt: {dt!r}\ngeometry: {case.geometry}\nyoungs_modulus: {youngs_modulus!r}\nvelocity: {velocity!r}\n")
