/* ----------------------------------------------------------------------
   fiberdt (MIT licence): the vibration energy of bonded fibers, compiled
   into LIGGGHTS-PUBLIC 3.8.0 (GPL-2.0-or-later).
   See compute_fiber_vibration.h.
------------------------------------------------------------------------- */

#include <vector>
#include "compute_fiber_vibration.h"
#include "atom.h"
#include "comm.h"
#include "update.h"
#include "error.h"

using namespace LAMMPS_NS;

#define INERTIA 0.4  // a solid sphere's moment of inertia over m r^2

namespace {

// The sums of one fiber, about the origin, accumulated in atom-ID order.
struct FiberSums {
  int molecule;
  double mass, kinetic, spin;
  double mx[3], mv[3], angular[3];
  double second[6];  // sum m x_a x_b: xx, yy, zz, xy, xz, yz
};

}

/* ---------------------------------------------------------------------- */

ComputeFiberVibration::ComputeFiberVibration(LAMMPS *lmp, int &iarg, int narg, char **arg) :
  Compute(lmp, iarg, narg, arg)
{
  if (narg != iarg) error->all(FLERR,"Illegal compute fiber/vibration command");
  if (!atom->sphere_flag) error->all(FLERR,"Compute fiber/vibration requires atom style sphere");
  if (!atom->molecule_flag) error->all(FLERR,"Compute fiber/vibration requires molecule IDs (one per fiber)");
  scalar_flag = 1;
  extscalar = 1;
}

/* ---------------------------------------------------------------------- */

void ComputeFiberVibration::init()
{
  if (comm->nprocs != 1) error->all(FLERR,"Compute fiber/vibration runs on one process");
  if (atom->map_style == 0) error->all(FLERR,"Compute fiber/vibration needs an atom map (atom_modify map array)");
  // compute_scalar visits atom IDs 1..natoms: a gap would leave spheres out
  if (!atom->tag_enable || !atom->tag_consecutive())
    error->all(FLERR,"Compute fiber/vibration needs consecutive atom IDs 1..N");
}

/* ---------------------------------------------------------------------- */

double ComputeFiberVibration::compute_scalar()
{
  invoked_scalar = update->ntimestep;
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  double *rmass = atom->rmass, *radius = atom->radius;
  int *mask = atom->mask, *molecule = atom->molecule;

  // fibers in the order their first sphere appears (as the Python meter)
  std::vector<FiberSums> fibers;
  const int natoms = static_cast<int>(atom->natoms);
  for (int tag = 1; tag <= natoms; tag++) {
    const int i = atom->map(tag);
    if (i < 0 || !(mask[i] & groupbit)) continue;
    size_t f = 0;
    while (f < fibers.size() && fibers[f].molecule != molecule[i]) f++;
    if (f == fibers.size()) {
      FiberSums fresh = {molecule[i], 0.0, 0.0, 0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}};
      fibers.push_back(fresh);
    }
    FiberSums &s = fibers[f];
    // J = 0.4 m r^2 grouped as fiberdt.physics.material.Material.moment_of_inertia
    const double m = rmass[i], j = INERTIA * rmass[i] * (radius[i] * radius[i]);
    const double x0 = x[i][0], x1 = x[i][1], x2 = x[i][2];
    const double v0 = v[i][0], v1 = v[i][1], v2 = v[i][2];
    const double w0 = omega[i][0], w1 = omega[i][1], w2 = omega[i][2];
    s.mass += m;
    s.spin += j;
    s.kinetic += m * (v0 * v0 + v1 * v1 + v2 * v2) + j * (w0 * w0 + w1 * w1 + w2 * w2);
    s.mx[0] += m * x0;
    s.mx[1] += m * x1;
    s.mx[2] += m * x2;
    s.mv[0] += m * v0;
    s.mv[1] += m * v1;
    s.mv[2] += m * v2;
    s.angular[0] += m * (x1 * v2 - x2 * v1) + j * w0;
    s.angular[1] += m * (x2 * v0 - x0 * v2) + j * w1;
    s.angular[2] += m * (x0 * v1 - x1 * v0) + j * w2;
    s.second[0] += m * x0 * x0;
    s.second[1] += m * x1 * x1;
    s.second[2] += m * x2 * x2;
    s.second[3] += m * x0 * x1;
    s.second[4] += m * x0 * x2;
    s.second[5] += m * x1 * x2;
  }

  double vibration = 0.0;
  for (size_t f = 0; f < fibers.size(); f++) {
    const FiberSums &s = fibers[f];
    const double big_m = s.mass;
    const double c[3] = {s.mx[0] / big_m, s.mx[1] / big_m, s.mx[2] / big_m};
    const double d[3] = {s.mv[0] / big_m, s.mv[1] / big_m, s.mv[2] / big_m};
    // about the centre of mass: L_c = L_0 - M c x V; S_c = S_0 - M c c^T
    const double lx = s.angular[0] - big_m * (c[1] * d[2] - c[2] * d[1]);
    const double ly = s.angular[1] - big_m * (c[2] * d[0] - c[0] * d[2]);
    const double lz = s.angular[2] - big_m * (c[0] * d[1] - c[1] * d[0]);
    const double sxx = s.second[0] - big_m * c[0] * c[0];
    const double syy = s.second[1] - big_m * c[1] * c[1];
    const double szz = s.second[2] - big_m * c[2] * c[2];
    const double sxy = s.second[3] - big_m * c[0] * c[1];
    const double sxz = s.second[4] - big_m * c[0] * c[2];
    const double syz = s.second[5] - big_m * c[1] * c[2];
    const double trace = sxx + syy + szz + s.spin;
    // the inertia tensor: trace 1 - S + sum J 1
    const double a = trace - sxx, b = trace - syy, e = trace - szz;
    const double fo = -sxy, g = -sxz, h = -syz;
    // L^T I^-1 L by cofactors of the symmetric [[a f g] [f b h] [g h e]]
    const double c00 = b * e - h * h, c11 = a * e - g * g, c22 = a * b - fo * fo;
    const double c01 = g * h - fo * e, c02 = fo * h - b * g, c12 = fo * g - a * h;
    const double determinant = a * c00 + fo * c01 + g * c02;
    const double quadratic =
      (c00 * lx * lx + c11 * ly * ly + c22 * lz * lz + 2.0 * (c01 * lx * ly + c02 * lx * lz + c12 * ly * lz)) / determinant;
    vibration += 0.5 * (s.kinetic - big_m * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - quadratic);
  }
  scalar = vibration;
  return scalar;
}

/* ----------------------------------------------------------------------
   Whether the library holds this project's styles (the worker asks
   through ctypes before it uses fiber/vibration).
------------------------------------------------------------------------- */

extern "C" int fiberdt_styles()
{
  return 1;
}
