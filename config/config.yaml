# The study of Schramm et al. (2019), as published, with the exact
# velocity-Verlet map, the 3D fiber and three collision geometries.
# Every key and its default: workflow/schemas/config.schema.yaml; how to
# write a study file: config/README.md.
# YAML note: write exponents with a sign (1.0e+9); PyYAML reads 1.0e9 as text.
material:
  radius: 1.0e-3      # m
  density: 2500.0     # kg/m^3
  poisson: 0.3
damping_mass: [full, effective]   # the dashpot mass: particle (slides) and reduced (the author's fork)
doe:
  youngs_modulus: {start: 1.0e+9, stop: 1.0e+10, levels: 15}   # Pa
  damping: {start: 0.0, stop: 200.0, levels: 15}               # beta
eigen:
  particles: [10, 11, 100, 500]   # 11: the LIGGGHTS fiber's length
  schemes: [euler, vv_paper, vv]
  solver: modal
fiber3d:
  particles: [11, 100, 500]
  schemes: [euler, vv]
  models: [guo, composite, fork]   # fork: the bond of the author's LIGGGHTS fork
liggghts:
  bond: [composite, fork]  # the composite fiber and the fork's own bond law (bond_style fiber)
  geometries: [head_on, crosswise, oblique]
  spheres_per_fiber: 11
  velocities: [1.0, 100.0]  # m/s, impact (closing) speed
  steps: 8000              # after contact, a full-length run; its bias: results/liggghts/detector.csv
  ke_tolerance: 1.0e-6     # a run fails when its energy > (1 + tol) x initial KE
  energy: vibration        # KE less each fiber's rigid motion (total: the study's; docs/liggghts.md)
  shards: 4                # separate Snakemake jobs per damping convention
  bisection: {start: bracketed, tolerance: 2.0e-3}
