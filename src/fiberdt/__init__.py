"""Critical time step of bonded, damped flexible fibers in DEM simulations.

The package holds the physics (bonded particle chains, update schemes, their
symbolic amplification matrices, stability solvers, reference time steps), the
regression of the study, and the LIGGGHTS driver. The Snakemake workflow under
``workflow/`` only adapts these modules to files.
"""

__version__ = "0.1.0"
