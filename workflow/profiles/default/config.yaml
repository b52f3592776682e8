# Local runs (used automatically as the workflow profile): two cores.
cores: 2
printshellcmds: true
rerun-incomplete: true
show-failed-logs: true
# Snakemake's default ILP scheduler solved a CBC problem each time a job
# finished or its timer fired: py-spy found the scheduler at 35 % of a core
# through the default study (about a sixth of a two-core machine). The
# greedy scheduler picks ready jobs by priority and costs far less (but see
# below); this workflow has no temp() files for the ILP to save space on.
scheduler: greedy
# Snakemake's own process, between jobs, measured with its RUSAGE_SELF on
# the smoke study from scratch (-j2, this machine): 134.7 CPU-s in a
# 332 s run (40 % of a core, a fifth of the machine), 74.3 CPU-s with the
# two settings below.
# The greedy scheduler ranks every ready job by the summed size of its inputs
# (to free temp() files early; this workflow has none), statting them all at
# each selection: ranked by priority alone.
scheduler-greedy-omit-prioritize-by-temp-and-input: true
# The job rate limiter re-runs the selection every timespan even when no job
# has finished (Snakemake's default, 100/1s: every second); a finished job
# triggers a selection by itself. Every 2 s halves the idle selections; it can
# keep Snakemake up to 2 s past its last job (the timer thread). Each pass
# of the loop starts one more timer, so every finished job adds a chain that
# re-runs the selection every timespan to the end (40 jobs of 0.5 s, -j2:
# 116 selections in 12 s; snakemake/snakemake PR 3744, open), each statting
# every ready job's inputs. A longer timespan
# does not pay here: the default study's stages after the LIGGGHTS DOE (170
# jobs) took 324.0 s at 1000/10s (20.7 s of Snakemake's own CPU) and 324.7 s
# at 1000/2s (40.4 s): the longer wait at the end ate what it saved.
max-jobs-per-timespan: 1000/2s
