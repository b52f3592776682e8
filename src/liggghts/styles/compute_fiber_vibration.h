/* ----------------------------------------------------------------------
   fiberdt (MIT licence): the vibration energy of bonded fibers, compiled
   into LIGGGHTS-PUBLIC 3.8.0 (GPL-2.0-or-later).

   compute ID group fiber/vibration

   A global scalar (J): the kinetic energy of the group's spheres,
   translational and rotational, less, per fiber (one molecule ID), the
   energy of its rigid motion: M V^2 / 2 of its centre of mass and
   L^T I^-1 L / 2 of its angular momentum L about the centre of mass
   (spheres' spin included) through its inertia tensor I (spheres as points
   about the centre, plus each sphere's own 0.4 m r^2). The energy the
   study's vibration criterion judges a run by (docs/liggghts.md, "The
   energy criterion"), the same arithmetic as the Python meter
   fiberdt.liggghts.energy.VibrationMeter, in atom-ID order, so that an
   energy check costs a compute instead of three gathers and a Python loop.
   One process only (the study's runs are serial).
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS

ComputeStyle(fiber/vibration,ComputeFiberVibration)

#else

#ifndef LMP_COMPUTE_FIBER_VIBRATION_H
#define LMP_COMPUTE_FIBER_VIBRATION_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeFiberVibration : public Compute {
 public:
  ComputeFiberVibration(class LAMMPS *, int &iarg, int, char **);
  ~ComputeFiberVibration() {}
  void init();
  double compute_scalar();
};

}

#endif
#endif
