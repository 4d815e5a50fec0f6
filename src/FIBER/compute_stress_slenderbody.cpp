/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "compute_stress_slenderbody.h"

#include "atom.h"
#include "atom_vec_fiberseg.h"
#include "domain.h"
#include "error.h"
#include "fiber_flow.h"
#include "fiber_quaternion.h"
#include "fix_fiber_inertialess.h"
#include "fix_fiber_joint.h"
#include "fmt/format.h"
#include "force.h"
#include "modify.h"
#include "pair.h"
#include "update.h"

#include <Eigen/Core>
#include <Eigen/Geometry>    // cross products
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

namespace {
constexpr double MY_PI = 3.14159265358979323846;
int axis_index(char c)
{
  return c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : -1;
}
}    // namespace

/* ---------------------------------------------------------------------- */

ComputeStressSlenderbody::ComputeStressSlenderbody(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), rp_fixed(-1.0), flow_dir(0), grad_dir(2), integrator(nullptr), joint(nullptr), contacts(nullptr),
    maxmol(0), multi_segment(false), min_image_centroids(false)
{
  const std::string usage = "; usage: compute ID group stress/slenderbody [rp <r_p>] "
                            "[shear <flow><gradient>, e.g. xz]";
  for (int iarg = 3; iarg < narg; iarg += 2) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg)
      error->all(FLERR, "Compute stress/slenderbody keyword " + key + " needs a value" + usage);
    const std::string val = arg[iarg + 1];
    if (key == "rp") {
      rp_fixed = utils::numeric(FLERR, val.c_str(), false, lmp);
      if (!(rp_fixed > 0.5))
        error->all(FLERR, fmt::format("Compute stress/slenderbody rp = {} is not allowed; the "
                                      "fiber aspect ratio must be > 0.5 (ln 2r_p > 0)", val));
    } else if (key == "shear") {
      const int a = val.size() == 2 ? axis_index(val[0]) : -1;
      const int b = val.size() == 2 ? axis_index(val[1]) : -1;
      if (a < 0 || b < 0 || a == b)
        error->all(FLERR, fmt::format("Compute stress/slenderbody shear {} is not allowed; give "
                                      "flow then gradient axis, two different of x y z (e.g. "
                                      "xz)", val));
      flow_dir = a;
      grad_dir = b;
    } else {
      error->all(FLERR, "Compute stress/slenderbody keyword " + key + " is unknown" + usage);
    }
  }
  vector_flag = 1;
  size_vector = 14;
  extvector = 0;
  timeflag = 1;
  vector = new double[size_vector];
}

/* ---------------------------------------------------------------------- */

void ComputeStressSlenderbody::init()
{
  if (!AtomVecFiberSeg::halflen_of(atom))
    error->all(FLERR, "Compute stress/slenderbody requires atom_style fiberseg");
  integrator = nullptr;
  for (int i = 0; i < modify->nfix; i++)
    if (strcmp(modify->fix[i]->style, "fiber/inertialess") == 0)
      integrator = static_cast<FixFiberInertialess *>(modify->fix[i]);
  if (!integrator)
    error->all(FLERR, "Compute stress/slenderbody needs fix fiber/inertialess (it takes the "
                      "viscosity eta0 from it)");
  const int ijoint = modify->find_fix_by_style("^fiber/joint$");
  joint = ijoint >= 0 ? static_cast<FixFiberJoint *>(modify->fix[ijoint]) : nullptr;
  contacts = force->pair_match("fiber/friction", 1, 0);
  if (contacts && groupbit != 1)
    error->all(FLERR, "Compute stress/slenderbody with pair_style fiber/friction needs group all: its "
                      "contact part (term c) covers every contact");
  fiber_geometry();
}

/* ----------------------------------------------------------------------
   fiber length L = sum of 2 l over its segments, r_p = L / (2 b)  (MODEL.md 1.1)
------------------------------------------------------------------------- */

void ComputeStressSlenderbody::fiber_geometry()
{
  const int nlocal = atom->nlocal;
  const tagint *molecule = atom->molecule;
  const double *radius = atom->radius, *halflen = AtomVecFiberSeg::halflen_of(atom);
  const int *mask = atom->mask;

  tagint mymax = 0;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) mymax = std::max(mymax, molecule[i]);
  MPI_Allreduce(&mymax, &maxmol, 1, MPI_LMP_TAGINT, MPI_MAX, world);

  const size_t nf = static_cast<size_t>(maxmol) + 1;
  const int n = static_cast<int>(nf);
  std::vector<double> len_local(nf, 0.0), len(nf), rad_local(nf, 0.0), rad(nf);
  std::vector<int> count_local(nf, 0);
  count.assign(nf, 0);
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const tagint m = molecule[i];
    if (m <= 0)
      error->one(FLERR, fmt::format("Compute stress/slenderbody: atom {} has fiber ID {}; every "
                                    "segment needs a fiber (molecule) ID > 0", atom->tag[i], m));
    len_local[m] += 2.0 * halflen[i];
    rad_local[m] = std::max(rad_local[m], radius[i]);
    count_local[m]++;
  }
  MPI_Allreduce(len_local.data(), len.data(), n, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(rad_local.data(), rad.data(), n, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(count_local.data(), count.data(), n, MPI_INT, MPI_SUM, world);

  inv_log2rp.assign(nf, 0.0);
  multi_segment = false;
  for (size_t m = 1; m < nf; m++) {
    if (count[m] == 0) continue;
    if (count[m] > 1) multi_segment = true;
    const double rp = rp_fixed > 0.0 ? rp_fixed : len[m] / (2.0 * rad[m]);
    if (!(rp > 0.5))
      error->all(FLERR, fmt::format("Compute stress/slenderbody: fiber {} has aspect ratio {} "
                                    "<= 0.5, ln(2 r_p) would not be positive", m, rp));
    inv_log2rp[m] = 1.0 / std::log(2.0 * rp);
  }
  centroid_local.assign(multi_segment ? 3 * nf : 0, 0.0);
  centroid.assign(multi_segment ? 3 * nf : 0, 0.0);
  ref_local.assign(multi_segment ? 3 * nf : 0, 0.0);
  ref.assign(multi_segment ? 3 * nf : 0, 0.0);
  // jointed fibers get their centroids along the joints (from fix
  // fiber/joint, whose init has set prev/next); others by minimum image
  min_image_centroids = false;
  if (multi_segment) {
    const tagint *prev = AtomVecFiberSeg::prev_of(atom), *next = AtomVecFiberSeg::next_of(atom);
    int loose = 0, any;
    for (int i = 0; i < nlocal; i++)
      if ((mask[i] & groupbit) && count[molecule[i]] > 1 && (!joint || (!prev[i] && !next[i]))) loose = 1;
    MPI_Allreduce(&loose, &any, 1, MPI_INT, MPI_MAX, world);
    min_image_centroids = any != 0;
  }
  if (multi_segment) {
    std::vector<tagint> mine(nf, MAXTAGINT);
    for (int i = 0; i < nlocal; i++)
      if (mask[i] & groupbit) mine[molecule[i]] = std::min(mine[molecule[i]], atom->tag[i]);
    ref_tag.assign(nf, 0);
    MPI_Allreduce(mine.data(), ref_tag.data(), n, MPI_LMP_TAGINT, MPI_MIN, world);
  }
}

/* Centroid of every fiber relative to its reference segment (MODEL.md 5.4
   term b), from minimum-image displacements: image flags are not used, since
   in long shear runs they wrap around (10 bits in this LAMMPS build) for
   fibers that stream across the box hundreds of times. Fibers must be
   shorter than half the box. */

void ComputeStressSlenderbody::fiber_centroids()
{
  const int nlocal = atom->nlocal;
  double **x = atom->x;
  const tagint *molecule = atom->molecule, *tag = atom->tag;
  const int *mask = atom->mask;
  const int n3 = static_cast<int>(ref.size());
  std::fill(ref_local.begin(), ref_local.end(), 0.0);
  for (int i = 0; i < nlocal; i++)
    if ((mask[i] & groupbit) && tag[i] == ref_tag[molecule[i]])
      for (int k = 0; k < 3; k++) ref_local[3 * molecule[i] + k] = x[i][k];
  MPI_Allreduce(ref_local.data(), ref.data(), n3, MPI_DOUBLE, MPI_SUM, world);
  std::fill(centroid_local.begin(), centroid_local.end(), 0.0);
  double d[3];
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const tagint m = molecule[i];
    relative_position(i, d);
    for (int k = 0; k < 3; k++) centroid_local[3 * m + k] += d[k] / count[m];
  }
  MPI_Allreduce(centroid_local.data(), centroid.data(), n3, MPI_DOUBLE, MPI_SUM, world);
}

/* dr_i = x_i - r_c of local atom i. Jointed fibers: from fix fiber/joint,
   which has each fiber in one unwrapped frame (exact in any box); others:
   the minimum-image centroid of fiber_centroids() (fibers shorter than half
   the box along each axis). */

void ComputeStressSlenderbody::offset_from_centroid(int i, double **joint_offsets, Eigen::Vector3d &dr)
{
  const tagint *prev = AtomVecFiberSeg::prev_of(atom), *next = AtomVecFiberSeg::next_of(atom);
  if (joint_offsets && (prev[i] || next[i])) {
    dr = Eigen::Map<const Eigen::Vector3d>(joint_offsets[i]);
    return;
  }
  double d[3];
  relative_position(i, d);
  const tagint m = atom->molecule[i];
  dr = Eigen::Vector3d(d[0] - centroid[3 * m], d[1] - centroid[3 * m + 1], d[2] - centroid[3 * m + 2]);
}

/* minimum-image position of local atom i relative to its fiber's reference */

void ComputeStressSlenderbody::relative_position(int i, double *d) const
{
  const tagint m = atom->molecule[i];
  for (int k = 0; k < 3; k++) d[k] = atom->x[i][k] - ref[3 * m + k];
  domain->minimum_image(d);
}

/* ----------------------------------------------------------------------
   sigma^p = sigma^(a) + sigma^(b), MODEL.md 5.4:
   (a) 4 pi eta0 l^3 / (3 ln 2r_p) [E.pp + pp.E - pp (p.E.p) - (p pdot + pdot p)],
       pdot = (omega - Omega) x p, the rotation relative to the fluid (5.2)
   (b) 4 pi eta0 l / ln 2r_p [v dr + dr v], v = (1 - pp/2)(U(r) - rdot),
       dr = r - r_c (minimum image within the fiber; zero for one-segment fibers)
   (c) contacts, below
   vector: 1-6 xx yy zz xy xz yz of the total, 7 eta_sp = sigma_fg/(eta0 Gamma_fg),
   8 N1 = sigma_ff - sigma_gg, 9-14 xx..yz of the contact part (c) alone
------------------------------------------------------------------------- */

void ComputeStressSlenderbody::compute_vector()
{
  invoked_vector = update->ntimestep;
  if (atom->natoms > 0 && maxmol == 0) fiber_geometry();
  if (multi_segment && min_image_centroids) fiber_centroids();
  // dr_i of every segment once, for terms (b) and (c)
  if (multi_segment) {
    offsets.resize(3 * static_cast<size_t>(atom->nlocal));
    double **joint_offsets = joint ? joint->centroid_offsets() : nullptr;
    Eigen::Vector3d dr;
    for (int i = 0; i < atom->nlocal; i++) {
      if (!(atom->mask[i] & groupbit) || atom->molecule[i] <= 0 || atom->molecule[i] > maxmol) continue;
      offset_from_centroid(i, joint_offsets, dr);
      for (int k = 0; k < 3; k++) offsets[3 * i + k] = dr[k];
    }
  }

  const FiberNumerics::AmbientFlow flow = integrator->current_flow();
  const double eta0 = integrator->viscosity();
  const int nlocal = atom->nlocal;
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  double **quat = AtomVecFiberSeg::quat_of(atom);
  const double *halflen = AtomVecFiberSeg::halflen_of(atom);
  const tagint *molecule = atom->molecule;
  const int *mask = atom->mask;

  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const tagint m = molecule[i];
    if (m <= 0 || m > maxmol) continue;    // not in the fiber table of init()
    const double l = halflen[i], il = inv_log2rp[m];
    const Eigen::Vector3d p = FiberNumerics::quat_axis(quat[i]);
    const Eigen::Vector3d Ep = flow.E * p;
    const Eigen::Vector3d pdot = (Eigen::Map<const Eigen::Vector3d>(omega[i]) - flow.Omega).cross(p);
    const Eigen::Matrix3d a = Ep * p.transpose() + p * Ep.transpose() -
        p.dot(Ep) * p * p.transpose() - (p * pdot.transpose() + pdot * p.transpose());
    S += (4.0 * MY_PI * eta0 * l * l * l / 3.0 * il) * a;
    if (multi_segment) {
      const Eigen::Map<const Eigen::Vector3d> xi(x[i]), vi(v[i]);
      const Eigen::Vector3d du = flow.velocity(xi) - vi;
      const Eigen::Vector3d vv = du - 0.5 * p.dot(du) * p;
      const Eigen::Map<const Eigen::Vector3d> dr(&offsets[3 * i]);
      S += (4.0 * MY_PI * eta0 * l * il) * (vv * dr.transpose() + dr * vv.transpose());
    }
  }
  // (c) contacts (MODEL.md 5.4): -1/V sum over contacts r_ab F_ab with r_ab
  // between the fiber centroids = pair virial sum (x_i - x_j) F_ij minus
  // sum_i dr_i F_i^contact (dr_i = x_i - r_c, zero for one-segment fibers)
  double local[12] = {S(0, 0), S(1, 1), S(2, 2), S(0, 1), S(0, 2), S(1, 2), 0, 0, 0, 0, 0, 0};
  if (contacts) {
    int dim;
    const double *W = static_cast<double *>(contacts->extract("contact_virial", dim));
    double **fc = static_cast<double **>(contacts->extract("fcontact", dim));
    // the contact forces of the velocity solve (friction, changes of
    // implicit normal forces), if it had contact rows
    double **ff = static_cast<double **>(integrator->extract("friction_force", dim));
    const double *Wf = static_cast<double *>(integrator->extract("friction_virial", dim));
    Eigen::Matrix3d C;
    C << W[0], W[3], W[4], W[3], W[1], W[5], W[4], W[5], W[2];
    C += (Eigen::Matrix3d() << Wf[0], Wf[3], Wf[4], Wf[3], Wf[1], Wf[5], Wf[4], Wf[5], Wf[2]).finished();
    if (multi_segment && fc) {
      for (int i = 0; i < nlocal; i++) {
        if (!(mask[i] & groupbit)) continue;
        const tagint m = molecule[i];
        if (m <= 0 || m > maxmol) continue;
        const Eigen::Map<const Eigen::Vector3d> dr(&offsets[3 * i]);
        Eigen::Vector3d Fi(fc[i][0], fc[i][1], fc[i][2]);
        if (ff) Fi += Eigen::Vector3d(ff[i][0], ff[i][1], ff[i][2]);
        C -= 0.5 * (dr * Fi.transpose() + Fi * dr.transpose());
      }
    }
    C = -C;
    const double c6[6] = {C(0, 0), C(1, 1), C(2, 2), C(0, 1), C(0, 2), C(1, 2)};
    for (int k = 0; k < 6; k++) {
      local[k] += c6[k];
      local[6 + k] = c6[k];
    }
  }
  double global[12];
  MPI_Allreduce(local, global, 12, MPI_DOUBLE, MPI_SUM, world);
  const double volume = domain->dimension == 3 ? domain->xprd * domain->yprd * domain->zprd
                                                : domain->xprd * domain->yprd;
  for (int k = 0; k < 6; k++) {
    vector[k] = global[k] / volume;
    vector[8 + k] = global[6 + k] / volume;
  }

  auto component = [this](int a, int b) {
    if (a == b) return vector[a];
    const int lo = std::min(a, b), hi = std::max(a, b);
    return lo == 0 ? vector[hi == 1 ? 3 : 4] : vector[5];
  };
  const double rate = flow.Gamma(flow_dir, grad_dir);
  vector[6] = rate != 0.0 ? component(flow_dir, grad_dir) / (eta0 * rate) : 0.0;
  vector[7] = component(flow_dir, flow_dir) - component(grad_dir, grad_dir);
}
