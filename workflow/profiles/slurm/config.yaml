# SLURM: snakemake --profile workflow/profiles/slurm
# Needs snakemake-executor-plugin-slurm (in requirements.lock). Threads and
# resources of rules live here, not in the study config.
executor: slurm
jobs: 100
latency-wait: 60
retries: 1
default-resources:
  slurm_partition: ""
  mem_mb: 2000
  runtime: 30
  cpus_per_task: 1
