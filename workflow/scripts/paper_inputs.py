"""Rule paper_inputs: the macros, derivation list and tables the paper inputs."""

import yaml

from fiberdt.presentation.paper import (
    PAPER_ALPHA_TABLES,
    PaperData,
    alpha_table,
    bonds_table,
    derivations,
    fork_examples_table,
    fork_table,
    numbers,
    paper_alpha_particles,
    published_table,
    validation_table,
)
from fiberdt.presentation.tables import costs_table
from fiberdt.study.alphas import read_alpha_tables
from fiberdt.study.atomic import write_text
from fiberdt.study.grid import read_table
from fiberdt.study.plan import Study
from fiberdt.study.reconciliation import read_published
from fiberdt.workflow.logs import log_to

log_to(snakemake.log[0])
inputs = snakemake.input
study = Study(snakemake.params.config)


def optional(key):
    return read_table(inputs[key]) if key in inputs.keys() else None


alpha = read_alpha_tables(inputs.alpha)
with open(inputs.provenance) as handle:
    provenance = yaml.safe_load(handle)
eigen_schemes = [s for s, _ in study.largest_eigen_cases()]
validated_bonds = study.liggghts_bonds if inputs.bond_validations else ()
data = PaperData(
    study=study,
    alpha=alpha,
    published=read_published(inputs.published),
    eigen={s: read_table(f) for s, f in zip(eigen_schemes, inputs.eigen, strict=True)},
    sweeps={m: read_table(f) for m, f in zip(study.sweep_models, inputs.sweeps, strict=True)},
    fiber3d={tuple(k): read_table(f) for k, f in zip(study.paper_fiber3d_cases(), inputs.fiber3d, strict=True)},
    liggghts=optional("liggghts"),
    velocity_effect=optional("velocity_effect"),
    validation=optional("validation"),
    detector=optional("detector"),
    reconciliation=optional("reconciliation"),
    fork=optional("fork"),
    costs=optional("costs"),
    provenance=provenance,
    bond_does={b: read_table(f) for b, f in zip(study.liggghts_bonds, inputs.bond_does, strict=True)},
    bond_validations={b: read_table(f) for b, f in zip(validated_bonds, inputs.bond_validations, strict=True)},
    blind_alpha=optional("blind_alpha"),
    free_fiber=optional("free_fiber"),
    fork_examples=optional("fork_examples"),
)
output = snakemake.output
dm = study.primary_damping_mass
write_text(output.numbers, numbers(data))
write_text(output.derivations, derivations(eigen_schemes))
write_text(output.published, published_table(data.reconciliation))
write_text(output.validation, validation_table(data.validation) if data.validation is not None else "% no validation in this study\n")
write_text(output.fork, fork_table(data.fork) if data.fork is not None else "% no fork verdict in this study\n")
write_text(
    output.fork_examples,
    fork_examples_table(data.fork_examples) if data.fork_examples is not None else "% no fork examples in this study\n",
)
write_text(output.costs, costs_table(data.costs) if data.costs is not None else "% no costs in this study\n")
write_text(output.bonds, bonds_table(data) if study.liggghts_bonds else "% no LIGGGHTS in this study\n")
for method in PAPER_ALPHA_TABLES:
    write_text(output[f"alpha_{method}"], alpha_table(alpha, method, dm, particles=paper_alpha_particles(study, method)))
