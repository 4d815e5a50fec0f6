// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_cluster.h"

#include "fiber_small_matrix.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

namespace FiberNumerics {

namespace {
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// a unit tangent basis of the plane normal to n
void tangents(const Eigen::Vector3d &n, Eigen::Vector3d &t1, Eigen::Vector3d &t2)
{
  t1 = n.unitOrthogonal();
  t2 = n.cross(t1);
}
}    // namespace

void solve_cluster(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
                   const std::vector<ClusterJoint> &joints, const std::vector<ClusterContact> &contacts,
                   ClusterResult &out)
{
  const int nb = static_cast<int>(bodies.size()), nj = static_cast<int>(joints.size());
  const int nc = static_cast<int>(contacts.size());
  std::vector<Mat6> M(nb);
  Eigen::VectorXd V0(6 * nb);
  for (int s = 0; s < nb; s++) {
    const ClusterBody &B = bodies[s];
    M[s].setZero();
    M[s].topLeftCorner<3, 3>() = axial(B.p, B.m.mu_t_par, B.m.mu_t_perp);
    M[s].bottomRightCorner<3, 3>() = axial(B.p, B.m.mu_r_par, B.m.mu_r_perp);
    V0.segment<3>(6 * s) = flow.velocity(B.x) + M[s].topLeftCorner<3, 3>() * B.F;
    V0.segment<3>(6 * s + 3) = flow.Omega + B.m.lambda * B.p.cross(flow.E * B.p) + M[s].bottomRightCorner<3, 3>() * B.T;
  }
  // tangent bases of the contacts (fixed for the whole solve)
  std::vector<Eigen::Matrix<double, 3, 2>> Tb(nc);
  for (int c = 0; c < nc; c++) {
    Eigen::Vector3d t1, t2;
    tangents(contacts[c].n, t1, t2);
    Tb[c].col(0) = t1;
    Tb[c].col(1) = t2;
  }
  std::vector<char> stick(nc);
  for (int c = 0; c < nc; c++) stick[c] = contacts[c].mu_s > 0.0;    // mu_s = 0: no row at all
  std::vector<Eigen::Vector3d> slip_force(nc, Eigen::Vector3d::Zero());    // known kinetic forces on b
  out.contacts.assign(nc, {false, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});

  Eigen::VectorXd V;
  for (int pass = 0; pass <= nc; pass++) {
    // rows: joints (3 each), sticking contacts (2 each); J as dense rows over 6 nb
    std::vector<int> rows_c;
    for (int c = 0; c < nc; c++)
      if (stick[c]) rows_c.push_back(c);
    const int nrow = 3 * nj + 2 * static_cast<int>(rows_c.size());
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(nrow, 6 * nb);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nrow);
    for (int k = 0; k < nj; k++) {
      const ClusterBody &A = bodies[joints[k].a], &Bb = bodies[joints[k].b];
      J.block<3, 3>(3 * k, 6 * joints[k].a) = Eigen::Matrix3d::Identity();
      J.block<3, 3>(3 * k, 6 * joints[k].a + 3) = -A.l * cross_matrix(A.p);
      J.block<3, 3>(3 * k, 6 * joints[k].b) = -Eigen::Matrix3d::Identity();
      J.block<3, 3>(3 * k, 6 * joints[k].b + 3) = -Bb.l * cross_matrix(Bb.p);
    }
    // known forces of sliding contacts enter the free velocities
    Eigen::VectorXd Vk = V0;
    for (int c = 0; c < nc; c++) {
      if (stick[c] || slip_force[c].isZero(0.0)) continue;
      const ClusterContact &C = contacts[c];
      Vec6 ga, gb;
      ga << -slip_force[c], C.ra.cross(-slip_force[c]);
      gb << slip_force[c], C.rb.cross(slip_force[c]);
      Vk.segment<6>(6 * C.a) += M[C.a] * ga;
      Vk.segment<6>(6 * C.b) += M[C.b] * gb;
    }
    for (size_t r = 0; r < rows_c.size(); r++) {
      const ClusterContact &C = contacts[rows_c[r]];
      const int row = 3 * nj + 2 * static_cast<int>(r);
      // u = (v_b + w_b x r_b + u_img) - (v_a + w_a x r_a); rows T^T u
      const Eigen::Matrix<double, 2, 3> Tt = Tb[rows_c[r]].transpose();
      J.block<2, 3>(row, 6 * C.b) = Tt;
      J.block<2, 3>(row, 6 * C.b + 3) = -Tt * cross_matrix(C.rb);
      J.block<2, 3>(row, 6 * C.a) = -Tt;
      J.block<2, 3>(row, 6 * C.a + 3) = Tt * cross_matrix(C.ra);
      rhs.segment<2>(row) = -Tt * C.image_velocity;
    }
    Eigen::MatrixXd MJt(6 * nb, nrow);
    for (int s = 0; s < nb; s++) MJt.middleRows<6>(6 * s) = M[s] * J.middleCols<6>(6 * s).transpose();
    const Eigen::MatrixXd W = J * MJt;
    rhs -= J * Vk;
    Eigen::VectorXd lam = nrow > 0 ? Eigen::VectorXd(W.ldlt().solve(rhs)) : Eigen::VectorXd();
    V = Vk + (nrow > 0 ? Eigen::VectorXd(MJt * lam) : Eigen::VectorXd::Zero(6 * nb));
    out.iterations = pass + 1;
    out.residual = nrow > 0 ? (J * V - (rhs + J * Vk)).cwiseAbs().maxCoeff() : 0.0;

    // Coulomb check: sticking contacts outside the disc start to slide
    bool changed = false;
    for (size_t r = 0; r < rows_c.size(); r++) {
      const int c = rows_c[r];
      const Eigen::Vector3d f = Tb[c] * lam.segment<2>(3 * nj + 2 * static_cast<int>(r));
      out.contacts[c].f = f;
      if (f.norm() > contacts[c].mu_s * contacts[c].fn) {
        stick[c] = 0;
        changed = true;
        // kinetic force: along the stick force (which opposed the sliding it
        // prevented), at the kinetic bound; mu_k = 0 (the paper) drops it
        slip_force[c] = contacts[c].mu_k * contacts[c].fn * f.normalized();
      }
    }
    if (!changed) break;
  }
  // final forces on the bodies: J^T lambda plus the known sliding forces
  out.Fc.assign(nb, Eigen::Vector3d::Zero());
  out.Tc.assign(nb, Eigen::Vector3d::Zero());
  for (int s = 0; s < nb; s++) {
    // generalised constraint force = M^-1 (V - V0)
    const Vec6 g = M[s].fullPivLu().solve(Vec6(V.segment<6>(6 * s) - V0.segment<6>(6 * s)));
    out.Fc[s] = g.head<3>();
    out.Tc[s] = g.tail<3>();
  }
  for (int c = 0; c < nc; c++) {
    const ClusterContact &C = contacts[c];
    out.contacts[c].stick = stick[c] != 0;
    if (!stick[c]) out.contacts[c].f = slip_force[c];
    const Eigen::Vector3d u = (V.segment<3>(6 * C.b) + V.segment<3>(6 * C.b + 3).cross(C.rb) + C.image_velocity) -
        (V.segment<3>(6 * C.a) + V.segment<3>(6 * C.a + 3).cross(C.ra));
    out.contacts[c].slip = u - C.n.dot(u) * C.n;
  }
}

}    // namespace FiberNumerics
