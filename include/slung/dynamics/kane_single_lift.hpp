// Kane model of a multirotor with a point-mass load on a rigid wire from its centre of gravity,
// thesis (3.29)-(3.36). Generalized coordinates eta = [p (m, {n} NED), phi_L, theta_L (rad)],
// velocities nu = [v (m/s, {n}), phi_L', theta_L' (rad/s)]. Load position
//   p_L = p + L [sin th, -sin ph cos th, cos ph cos th]   (ph = phi_L about x, th = theta_L about
//   y).
// M*, C* are derived here (the printed (3.31)-(3.32) are garbled): see docs/seed-notes.md.
#pragma once

#include <Eigen/Core>

namespace slung {

using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;
using Mat32 = Eigen::Matrix<double, 3, 2>;

struct KaneParams {
  double m_c = 2.5;   // multirotor mass (kg)
  double m_L = 0.25;  // load mass (kg)
  double L = 4.2;     // wire length (m)
  double d = 0.0;     // linear swing damping on phi_L', theta_L' (N m s/rad), D = diag(0,0,0,d,d)
  double epsilon = 0.0;  // singularity-avoidance term of (3.35)-(3.36) (kg m^2); 0 = exact model
  double g = 9.81;       // gravity (m/s^2), +z in NED
};

// Model terms at one configuration.
struct KaneTerms {
  Mat5 M;               // (3.31)/(3.35) inertia matrix
  Mat5 C;               // (3.32)/(3.36) Coriolis/centripetal matrix (Christoffel), columns 1-3 zero
  Vec5 G;               // (3.30) gravity vector (left-hand side)
  Mat32 J;              // d p_L / d(phi_L, theta_L)
  Mat32 Jdot;           // time derivative of J
  Eigen::Vector3d r_L;  // p_L - p (m)
};

// Fills M, C, G, J, Jdot, r_L for angles (ph, th) and rates (dph, dth).
void kane_terms(const KaneParams& k, double ph, double th, double dph, double dth, KaneTerms& out);

// Solves (3.29) M nu' = tau_gen - C nu - G - D nu for nu', where tau_gen is the total
// generalized force (F + w on rows 1-3, load forces mapped through [I3, J]^T).
// Uses the block structure of M (Schur complement on the angle block).
Vec5 kane_accel(const KaneParams& k, const KaneTerms& t, const Vec5& nu, const Vec5& tau_gen);

// Generalized force of a force f (N, {n}) applied at the load: [f; J^T f].
inline Vec5 load_generalized_force(const KaneTerms& t, const Eigen::Vector3d& f) {
  Vec5 q;
  q.head<3>() = f;
  q.tail<2>() = t.J.transpose() * f;
  return q;
}

// The pivot damping -d [ph', th'] as a pair of internal forces: f on the load, -f on the
// multirotor, with f perpendicular to the wire and J^T f = -d [ph', th'] (cos th != 0).
Eigen::Vector3d pivot_damping_force(const KaneParams& k, const KaneTerms& t, double dph,
                                    double dth);

// Total mechanical energy for a constant applied force F_const (N) on the multirotor:
// kinetic + gravity potential - F_const . p. Conserved when d = 0 and there is no wind.
double kane_energy(const KaneParams& k, const Eigen::Vector3d& p, const Vec5& nu, double ph,
                   double th, const Eigen::Vector3d& F_const);

}  // namespace slung
