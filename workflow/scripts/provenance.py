"""Rule provenance: software versions and the hash of the study config."""

from fiberdt.io import write_text
from fiberdt.logs import log_to
from fiberdt.provenance import provenance

log_to(snakemake.log[0])
write_text(snakemake.output[0], provenance(snakemake.params.config))
