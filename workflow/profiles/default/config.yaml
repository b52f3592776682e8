# Local runs (used automatically as the workflow profile): two cores.
cores: 2
printshellcmds: true
rerun-incomplete: true
show-failed-logs: true
# Snakemake's default ILP scheduler solved a CBC problem each time a job
# finished or its timer fired: py-spy found the scheduler at 35 % of a core
# through the default study (about a sixth of a two-core machine). The
# greedy scheduler picks ready jobs by priority and costs next to nothing;
# this workflow has no temp() files for the ILP to save space on.
scheduler: greedy
