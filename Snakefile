# The workflow lives in workflow/Snakefile; this file lets `snakemake` run
# from the repository root. Snakemake keeps the default target of the file it
# was started with, so the study's `rule all` is re-exported here, and it
# looks for the workflow profile in ./profiles (a link to workflow/profiles).


include: "workflow/Snakefile"


rule study:
    default_target: True
    input:
        rules.all.input,
