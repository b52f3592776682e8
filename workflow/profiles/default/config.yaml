# Local runs (used automatically as the workflow profile): two cores.
cores: 2
printshellcmds: true
rerun-incomplete: true
show-failed-logs: true
