"""Rule method_costs: the cost of each method side by side, from the
pipeline's benchmarks and in-process timings."""

from fiberdt.presentation.tables import costs_table, to_markdown
from fiberdt.study.atomic import write_csv, write_text
from fiberdt.study.grid import read_table
from fiberdt.study.labels import LIGGGHTS_BOND_LABELS
from fiberdt.study.method_costs import COST_FORMATS, method_costs, read_benchmarks
from fiberdt.workflow.logs import log_to

log = log_to(snakemake.log[0])
inputs = snakemake.input
eigen_points = sum(len(read_table(f)) for f in inputs.eigen)
fiber3d_points = sum(len(read_table(f)) for f in inputs.fiber3d)
# every bond's DOE and blind sample, in the plan's order (the first bond first), by the bond's label
bonds = [key.removeprefix("liggghts_") for key in inputs.keys() if key.startswith("liggghts_")]
liggghts = {LIGGGHTS_BOND_LABELS[b]: read_table(inputs[f"liggghts_{b}"]) for b in bonds}
blind = {LIGGGHTS_BOND_LABELS[b]: read_table(inputs[f"blind_{b}"]) for b in bonds if f"blind_{b}" in inputs.keys()}
sample = read_table(inputs.sample) if "sample" in inputs.keys() else None
table = method_costs(
    read_benchmarks(inputs.eigen_benchmarks),
    eigen_points,
    sample,
    read_benchmarks(inputs.fiber3d_benchmarks),
    fiber3d_points,
    liggghts,
    blind,
)
log.info("\n%s", table.to_string())
write_csv(snakemake.output.csv, table)
write_text(snakemake.output.tex, costs_table(table))
write_text(snakemake.output.md, to_markdown(table, COST_FORMATS))
