$schema: "https://json-schema.org/draft/2020-12/schema"
$id: "config.schema.yaml"
title: Critical time step study
description: >
  One study of the critical time step of bonded, damped fibers. Every key has
  a default; a study file only names what it changes (config/README.md).
  Upper limits keep a study within what the solvers and a two-core machine
  can do; each says why in its description.
type: object
additionalProperties: false
$defs:
  range:
    type: object
    additionalProperties: false
    required: [start, stop]
    properties:
      start: {type: number}
      stop: {type: number}
      levels:
        type: integer
        minimum: 1
        maximum: 10000
        default: 15
        description: "at most 10000 levels: every level is one solve per case, and the tables and figures hold every point"
      spacing: {type: string, enum: [linear, log], default: linear}
  scheme:
    type: string
    enum: [euler, vv_paper, vv]
  damping_mass:
    type: string
    enum: [full, effective]
  geometry:
    type: string
    enum: [head_on, crosswise, oblique]
  bond:
    type: string
    enum: [composite, fork, guo]
  finite_positive: {type: number, exclusiveMinimum: 0}
properties:
  material:
    description: Spheres and bond section (SI units).
    type: object
    additionalProperties: false
    default: {}
    properties:
      radius: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 1.0e-3, description: "sphere radius r, m (at most 1 m)"}
      density: {type: number, exclusiveMinimum: 0, maximum: 1.0e+5, default: 2500.0, description: "density rho, kg/m^3 (at most 1e5)"}
      poisson: {type: number, exclusiveMinimum: -1, exclusiveMaximum: 0.5, default: 0.3, description: Poisson ratio nu}
      bond_radius_ratio: {type: number, exclusiveMinimum: 0, maximum: 10, default: 1.0, description: "bond radius r_b over r (at most 10)"}
      shear_form:
        description: "K_t = K_n / (2 (1 + nu)) (one_plus_nu, the shear modulus) or the slides' 2 (1 - nu)"
        type: string
        enum: [one_plus_nu, one_minus_nu]
        default: one_plus_nu
  damping_mass:
    description: >
      Mass in the bond dashpot 2 beta sqrt(M K): the particle mass (full) or the
      reduced mass m/2 (effective). A list runs the study for each.
    default: [full, effective]
    oneOf:
      - $ref: "#/$defs/damping_mass"
      - type: array
        items: {$ref: "#/$defs/damping_mass"}
        minItems: 1
        uniqueItems: true
  doe:
    description: Full factorial design (docs/method.md, section 6).
    type: object
    additionalProperties: false
    default: {}
    properties:
      youngs_modulus:
        $ref: "#/$defs/range"
        default: {start: 1.0e+9, stop: 1.0e+10, levels: 15}
        description: "bond Young's modulus E, Pa; at most 1e13 (beyond, LIGGGHTS' steps leave double precision)"
        properties:
          start: {maximum: 1.0e+13}
          stop: {maximum: 1.0e+13}
      damping:
        $ref: "#/$defs/range"
        default: {start: 0.0, stop: 200.0, levels: 15}
        description: "bond damping coefficient beta; at most 1e4"
        properties:
          start: {maximum: 1.0e+4}
          stop: {maximum: 1.0e+4}
  eigen:
    description: The eigenvalue method on an axial chain (docs/method.md, sections 3-5).
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: true}
      particles:
        type: array
        items:
          type: integer
          minimum: 2
          maximum: 10000000
          description: "at most 1e7: the modal solver is O(N) (the dense one takes at most 2000)"
        minItems: 1
        maxItems: 50
        uniqueItems: true
        default: [10, 11, 100, 500]
      schemes:
        type: array
        items: {$ref: "#/$defs/scheme"}
        minItems: 1
        uniqueItems: true
        default: [euler, vv_paper, vv]
      solver:
        description: modal (exact per-mode bounds, O(N)) or dense (eigenvalues of the full matrix, O(N^3))
        type: string
        enum: [modal, dense]
        default: modal
  fiber3d:
    description: The 3D fiber, six degrees of freedom per sphere (docs/method.md, section 9).
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: true}
      particles:
        type: array
        items:
          type: integer
          minimum: 2
          maximum: 1000000
          description: "at most 1e6 (vv, O(N)); Euler takes at most 1000 and vv_paper 200 (dense solves)"
        minItems: 1
        maxItems: 50
        uniqueItems: true
        default: [11, 100, 500]
      schemes:
        type: array
        items: {$ref: "#/$defs/scheme"}
        minItems: 1
        uniqueItems: true
        default: [euler, vv]
      models:
        description: guo (Guo's bond, every dashpot with its moment), composite (the LIGGGHTS fiber as built, docs/liggghts.md) and fork (the author's LIGGGHTS fork as its code computes it, docs/method.md, section 10)
        type: array
        items: {type: string, enum: [guo, composite, fork]}
        minItems: 1
        uniqueItems: true
        default: [guo, composite, fork]
      solver:
        description: structured (exact fast solvers where proven, dense otherwise) or dense (every block densely)
        type: string
        enum: [structured, dense]
        default: structured
      sweep:
        description: Alpha of the 3D fiber against N (vv, the structured solver); inf stands for the infinite fiber
        type: array
        items:
          anyOf:
            - {type: integer, minimum: 2, maximum: 1000000}
            - {const: "inf", description: the infinite fiber}
        uniqueItems: true
        maxItems: 60
        default: [2, 3, 5, 8, 11, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, inf]
  liggghts:
    description: The bisection ("Python") method on Debian's LIGGGHTS (docs/liggghts.md).
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: true}
      geometries:
        description: head_on (end to end, along the axis), crosswise (B across A's middle), oblique (an off-axis end impact)
        type: array
        items: {$ref: "#/$defs/geometry"}
        minItems: 1
        uniqueItems: true
        default: [head_on, crosswise, oblique]
      oblique:
        description: The oblique geometry
        type: object
        additionalProperties: false
        default: {}
        properties:
          angle: {type: number, minimum: 0, maximum: 90, default: 30.0, description: "angle between the fibers' axes, degrees"}
          offset: {type: number, minimum: 0, exclusiveMaximum: 2, default: 0.5, description: "sideways offset of B's first sphere, radii"}
      bond:
        description: >
          The bond law of the LIGGGHTS fibers (docs/liggghts.md): composite (harmonic bond plus glued
          contact, Debian's LIGGGHTS), fork (the project's bond_style fiber, model fork: the author's
          fork's bond as its code computes it) or guo (bond_style fiber, model guo: the shear dashpot
          with its moment); fork and guo need the library built from source (make setup). Each is
          predicted by the 3D eigen model of the same name. A list runs the LIGGGHTS experiments for
          each; the first is the one the detector, the snapshot and the LIGGGHTS figures show.
        default: [composite, fork]
        oneOf:
          - $ref: "#/$defs/bond"
          - type: array
            items: {$ref: "#/$defs/bond"}
            minItems: 1
            uniqueItems: true
      spheres_per_fiber:
        type: integer
        minimum: 2
        maximum: 200
        default: 11
        description: "at most 200 per fiber: each run is O(N) per step and the bisection takes a few hundred runs per point"
      velocities:
        description: Impact (closing) velocities of the DOE, m/s; the largest also sets the Hertz step of the eigen tables.
        type: array
        items:
          type: number
          exclusiveMinimum: 0
          maximum: 1000
          description: "at most 1000 m/s"
        minItems: 1
        maxItems: 20
        uniqueItems: true
        default: [1.0, 100.0]
      gap: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.001, description: "initial gap between the fibers in radii (at most 10)"}
      steps:
        description: "steps simulated after contact by a full-length run (unless time is set); at most 1e6. A finite run puts the step above the long-run boundary by the detector's bias (results/liggghts/detector.csv, the paper's detector paragraph)"
        type: integer
        minimum: 1
        maximum: 1000000
        default: 8000
      time:
        description: time simulated after contact, per run, s; replaces steps when set
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 1.0
        default: null
      chunk_steps: {type: integer, minimum: 1, maximum: 100000, default: 20, description: "steps before the first kinetic energy check (and between checks when chunk_growth is 1)"}
      chunk_growth:
        description: "each chunk between energy checks about this many times the last, a whole number of chunk_steps (1: a check every chunk_steps steps); undamped fibers (beta = 0) always keep 1 (docs/liggghts.md)"
        type: number
        minimum: 1
        maximum: 10
        default: 1.1
      chunk_max: {type: integer, minimum: 1, maximum: 1000000, default: 1000, description: "longest chunk between energy checks, steps (at least chunk_steps)"}
      ke_tolerance:
        description: a run fails when KE exceeds (1 + ke_tolerance) x initial KE; below 1
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 1.0e-6
      energy:
        description: "the energy a run must keep below (1 + ke_tolerance) x its initial kinetic energy: vibration (the kinetic energy less each fiber's rigid translation and rotation; blind to the spin-up of the fork's bond) or total (ke + rke, the study's criterion; the blind sample always uses it). docs/liggghts.md, 'The energy criterion'"
        type: string
        enum: [vibration, total]
        default: vibration
      shards:
        type: integer
        minimum: 1
        maximum: 1000
        default: 4
        description: "DOE split into this many Snakemake jobs per damping convention (at most 1000, and at most one per point)"
      timeout: {type: number, exclusiveMinimum: 0, maximum: 86400, default: 600, description: "seconds per run before the worker is replaced (at most a day)"}
      bisection:
        type: object
        additionalProperties: false
        default: {}
        properties:
          start:
            description: bracketed (around the 3D prediction of the fiber's bond model) or blind (the study's first guess)
            type: string
            enum: [bracketed, blind]
            default: bracketed
          tolerance: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 2.0e-3, description: "relative width of the final bracket, below 1"}
          bracket: {type: number, exclusiveMinimum: 1, maximum: 100, default: 1.01, description: "first bracket [pred / b, pred * sqrt(b)]"}
          first_guess: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 1.0e-6, description: "blind start, s"}
          max_runs: {type: integer, minimum: 2, maximum: 1000, default: 80}
          run_length:
            description: "full (every run liggghts.steps long) or model (a run where the bond's model says every mode decays, a damped fiber below the predicted step, runs decaying_steps, its stable verdict confirmed at full length if it ends the bisection; the result is the full-length one: docs/liggghts.md)"
            type: string
            enum: [model, full]
            default: model
          decaying_steps:
            description: "steps after contact of a run the model says decays (run_length model); sets only the cost"
            type: integer
            minimum: 1
            maximum: 1000000
            default: 500
          blind_sample:
            description: DOE points (spread over the DOE) also bisected from the study's blind start, to compare the cost
            type: integer
            minimum: 0
            maximum: 1000
            default: 12
      model:
        description: The glued-contact bond (docs/liggghts.md)
        type: object
        additionalProperties: false
        default: {}
        properties:
          overlap: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.5, default: 0.15, description: glued overlap over radius}
          contact_share: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.9, description: share of the axial stiffness in the contact}
      impact:
        description: Contact between the two fibers
        type: object
        additionalProperties: false
        default: {}
        properties:
          stiffness_ratio: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 1.0, description: "kn over the bond's K_n A_b"}
          friction: {type: number, minimum: 0, maximum: 1000, default: 0.5}
          damping: {type: number, minimum: 0, maximum: 1.0e+6, default: 0.0, description: "gamman_abs = gammat_abs, N s/m"}
      validation:
        description: One straight chain per bond, one mode family perturbed at a time, against the 3D model of that bond
        type: object
        additionalProperties: false
        default: {}
        properties:
          enabled: {type: boolean, default: true}
          betas:
            type: array
            items: {type: number, minimum: 0, maximum: 1.0e+4}
            minItems: 1
            maxItems: 50
            default: [0.0, 0.5, 2.0, 10.0, 100.0]
          perturbations:
            type: array
            items: {type: string, enum: [axial, lateral, twist]}
            minItems: 1
            uniqueItems: true
            default: [axial, lateral, twist]
          youngs_modulus: {type: number, exclusiveMinimum: 0, maximum: 1.0e+13, default: 1.0e+9}
          perturbation: {type: number, exclusiveMinimum: 0, maximum: 10, default: 1.0e-3, description: "RMS velocity, m/s (twist: RMS angular velocity times r)"}
          steps: {type: integer, minimum: 1, maximum: 1000000, default: 20000}
      detector:
        description: The detector's bias, measured (docs/liggghts.md, the detector)
        type: object
        additionalProperties: false
        default: {}
        properties:
          enabled: {type: boolean, default: true}
          steps:
            description: run lengths (steps after contact) of the sweep
            type: array
            items: {type: integer, minimum: 1, maximum: 1000000}
            minItems: 1
            maxItems: 20
            default: [1000, 2000, 4000, 8000, 16000, 32000]
          ke_tolerances:
            type: array
            items: {type: number, minimum: 0, exclusiveMaximum: 1}
            minItems: 1
            maxItems: 20
            default: [1.0e-3, 1.0e-6, 1.0e-9]
          betas:
            type: array
            items: {type: number, minimum: 0, maximum: 1.0e+4}
            minItems: 1
            maxItems: 20
            default: [2.0, 50.0]
          tolerance:
            description: "relative width of each detector bisection's final bracket (finer than the DOE's bisection.tolerance, so that a bias below it shows)"
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
            default: 2.0e-4
  time_step_rules:
    description: >
      The time-step rules DEM users rely on (fiberdt.physics.rules, docs/method.md, section 11)
      against the exact step of the 3D fiber under velocity Verlet, over the DOE of every bond
      model and N of the fiber3d section (needs fiber3d).
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: true}
      names:
        description: the rules compared, by name (default every rule)
        type: array
        items:
          type: string
          enum: [rayleigh, rayleigh_10, rayleigh_20, rayleigh_40, hertz_slides, hertz_liggghts, pwave, pwave_03, yade_gsts, yade_gsts_viscous, mercury, gershgorin, damped_mode, guo, fitted, fork_getmindt, fork_examples]
        minItems: 1
        uniqueItems: true
        default: [rayleigh, rayleigh_10, rayleigh_20, rayleigh_40, hertz_slides, hertz_liggghts, pwave, pwave_03, yade_gsts, yade_gsts_viscous, mercury, gershgorin, damped_mode, guo, fitted, fork_getmindt, fork_examples]
  fit:
    type: object
    additionalProperties: false
    default: {}
    properties:
      confidence: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.95}
  published_values:
    description: The study's published alpha values (reference data, cited in the file); a path inside the repository.
    type: string
    minLength: 1
    maxLength: 255
    default: config/published_values.csv
  fork_examples:
    description: The fiber decks of the author's LIGGGHTS fork (facts with their source lines), whose steps the study judges; a path inside the repository.
    type: string
    minLength: 1
    maxLength: 255
    default: config/fork_examples.csv
