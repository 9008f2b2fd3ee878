// Multibody engine: N rigid or point-mass bodies joined by cables, thesis Chapter 4, with the
// Udwadia-Kalaba equation (4.4)/(4.51). Frames {n} NED; rigid-body attitude as a unit
// quaternion; generalized velocities per body [v ({n}, m/s), omega ({b}, rad/s)] (omega only
// for rigid bodies); generalized accelerations [v', omega'].
//
// Rigid cables are inequality constraints: g_i = |L_i| - d_i <= 0 with tension >= 0, where
// L_i = p_a + R_a r_a - p_b - R_b r_b (4.31)-(4.32). Elastic cables are springs (7.8), (7.19)
// with damping, pulling only when stretched.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/QR>
#include <string>
#include <vector>

#include "slung/dynamics/multirotor.hpp"

namespace slung {

enum class BodyKind { kRigid, kPoint };

struct BodySpec {
  std::string name;
  BodyKind kind = BodyKind::kRigid;
  double mass = 1.0;                      // kg
  Vec3 inertia = Vec3(0.03, 0.03, 0.05);  // principal inertia about the CG (kg m^2), {b}
};

enum class CableKind { kRigid, kElastic };

struct CableSpec {
  int body_a = 0, body_b = 1;  // indices into the body list; a is the "from" end
  Vec3 r_a = Vec3::Zero();     // attachment on body a, {b_a} (m); ignored for a point body
  Vec3 r_b = Vec3::Zero();     // attachment on body b, {b_b} (m)
  double length = 1.0;         // unstretched length d (m)
  CableKind kind = CableKind::kRigid;
  double stiffness = 0.0;    // elastic: N/m, (7.19) sigma = k (|L| - d)
  double damping = 0.0;      // elastic: N s/m on the stretch rate
  double restitution = 0.0;  // rigid: along-cable restitution when it snaps taut, [0, 1]
};

// Drift stabilization of rigid cables (Baumgarte, Section 4.4.4): g'' + 2 alpha g' + beta^2 g = 0.
struct Stabilization {
  bool enabled = true;
  double alpha = 20.0;  // 1/s
  double beta = 20.0;   // 1/s
};

struct MultibodyModel {
  std::vector<BodySpec> bodies;
  std::vector<CableSpec> cables;
  Stabilization stabilization;
  // A slack rigid cable within taut_gap of its length and shortening slower than taut_rate is
  // re-offered to the active set at each step start (resting contact; its multiplier decides).
  double taut_gap = 1e-4;   // m
  double taut_rate = 0.02;  // m/s
  double g = 9.81;
  // Layout, filled by finalize(): offsets into the state vector x and the velocity vector nu.
  std::vector<int> x_off, v_off;
  int nx = 0, nv = 0;
  void finalize();
  int dof(int b) const { return bodies[b].kind == BodyKind::kRigid ? 6 : 3; }
};

// State vector per body: p(3), v(3) and, for rigid bodies, q(4: w, x, y, z), omega(3).
using MbVector = Eigen::VectorXd;

// Applied loads per body: force at the CG in {n} (N) and torque in {b} (N m), gravity excluded.
struct MbLoads {
  std::vector<Vec3> force, torque;
};

// Per-cable quantities of the last evaluation.
struct CableInfo {
  Vec3 end_a = Vec3::Zero(), end_b = Vec3::Zero();  // attachment points in {n}
  double length = 0.0;                              // |L| (m)
  double rate = 0.0;                                // d|L|/dt (m/s)
  double tension = 0.0;                             // N, >= 0
  double impulse = 0.0;                             // N s of the last snap (mb_resolve_taut), >= 0
  bool active = false;                              // rigid cable taut and in the constraint set
};

// Preallocated scratch space; build once per model with init().
struct MbWorkspace {
  void init(const MultibodyModel& m);
  std::vector<Mat3> R;
  std::vector<Vec3> omega;
  MbVector nu, acc_u, acc, minv;
  MbVector dq;  // position correction of mb_resolve_taut
  std::vector<CableInfo> cable;
  // Constraint rows of the active rigid cables: 6 coefficients on each end body.
  Eigen::Matrix<double, Eigen::Dynamic, 6> ja, jb;
  Eigen::VectorXd rhs, lambda;
  Eigen::MatrixXd K;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
  std::vector<Vec3> f_tot, t_tot;
  Eigen::VectorXd target;          // impulse targets (mb_resolve_taut)
  std::vector<unsigned char> use;  // cable set of an impulse solve
  std::vector<int> rigid;   // indices of the rigid cables; row k of K belongs to cable rigid[k]
  int fallback_solves = 0;  // rank-deficient constraint sets solved by the pseudo-inverse
};

// Which rigid cables are taut (in the constraint set): part of the simulation state.
using ActiveSet = std::vector<unsigned char>;

// Sets x from positions, velocities, attitudes and body rates.
void mb_set_body(const MultibodyModel& m, MbVector& x, int b, const Vec3& p, const Vec3& v,
                 const Quat& q = Quat::Identity(), const Vec3& omega = Vec3::Zero());
inline Vec3 mb_position(const MultibodyModel& m, const MbVector& x, int b) {
  return x.segment<3>(m.x_off[b]);
}
inline Vec3 mb_velocity(const MultibodyModel& m, const MbVector& x, int b) {
  return x.segment<3>(m.x_off[b] + 3);
}
Quat mb_attitude(const MultibodyModel& m, const MbVector& x, int b);
Vec3 mb_body_rate(const MultibodyModel& m, const MbVector& x, int b);

// A point fixed on a rigid body at r ({b}, m), from the body's position p and velocity v ({n})
// and its attitude R_nb and body rate omega ({b}): its position and, (4.38) d/dt (R r) =
// R (omega x r), its velocity ({n}).
inline void body_point(const Vec3& p, const Vec3& v, const Mat3& R, const Vec3& omega,
                       const Vec3& r, Vec3& pos, Vec3& vel) {
  pos = p + R * r;
  vel = v + R * omega.cross(r);
}

// Cable geometry (ends, length, rate) for all cables at x; fills ws.cable and ws.R/omega.
void mb_kinematics(const MultibodyModel& m, MbWorkspace& ws, const MbVector& x);

// Constrained accelerations (4.51) at x under `loads`, with the rigid cables in `active` as
// constraints; when `select_active`, cables whose multiplier would push are dropped one at a
// time (the active set) and `active` is updated. Fills dx and ws.cable (tensions).
void mb_derivative(const MultibodyModel& m, MbWorkspace& ws, const MbVector& x,
                   const MbLoads& loads, MbVector& dx, ActiveSet& active,
                   bool select_active = false);

// Elastic cable tension (7.19) with damping, >= 0.
double elastic_tension(const CableSpec& c, double length, double rate);

// After a step: rigid cables that were slack and are now at or beyond their length snap taut.
// Applies one impulsive velocity change for all of them together (restitution law on the
// along-cable velocity, the already taut cables kept rigid, pulling impulses only) and projects
// the positions back onto the cable lengths. Returns the number of cables that snapped.
int mb_resolve_taut(const MultibodyModel& m, MbWorkspace& ws, MbVector& x, ActiveSet& active);

// Initial active set: every rigid cable that is not marked slack.
ActiveSet mb_initial_active(const MultibodyModel& m, const std::vector<bool>& slack);

// Makes the velocities consistent with the taut rigid cables (no along-cable rates) by the
// mass-weighted projection nu <- nu - M^-1 A^T (A M^-1 A^T)^+ A nu.
void mb_project_velocities(const MultibodyModel& m, MbWorkspace& ws, MbVector& x,
                           const ActiveSet& active);

// Kinetic energy + gravity potential (J).
double mb_energy(const MultibodyModel& m, const MbVector& x);

}  // namespace slung
