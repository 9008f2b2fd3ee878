#include "slung/dynamics/multibody.hpp"

#include <algorithm>
#include <cmath>

namespace slung {

void MultibodyModel::finalize() {
  x_off.clear();
  v_off.clear();
  nx = nv = 0;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    x_off.push_back(nx);
    v_off.push_back(nv);
    nx += bodies[b].kind == BodyKind::kRigid ? 13 : 6;
    nv += dof(static_cast<int>(b));
  }
}

void MbWorkspace::init(const MultibodyModel& m) {
  const std::size_t nb = m.bodies.size();
  R.assign(nb, Mat3::Identity());
  omega.assign(nb, Vec3::Zero());
  f_tot.assign(nb, Vec3::Zero());
  t_tot.assign(nb, Vec3::Zero());
  nu.setZero(m.nv);
  acc_u.setZero(m.nv);
  acc.setZero(m.nv);
  dq.setZero(m.nv);
  minv.setZero(m.nv);
  for (std::size_t b = 0; b < nb; ++b) {
    const int o = m.v_off[b];
    minv.segment<3>(o).setConstant(1.0 / m.bodies[b].mass);
    if (m.bodies[b].kind == BodyKind::kRigid)
      minv.segment<3>(o + 3) = m.bodies[b].inertia.cwiseInverse();
  }
  cable.assign(m.cables.size(), CableInfo{});
  rigid.clear();
  for (std::size_t i = 0; i < m.cables.size(); ++i)
    if (m.cables[i].kind == CableKind::kRigid) rigid.push_back(static_cast<int>(i));
  const Eigen::Index p = static_cast<Eigen::Index>(rigid.size());
  ja.setZero(p, 6);
  jb.setZero(p, 6);
  rhs.setZero(p);
  lambda.setZero(p);
  target.setZero(p);
  use.assign(m.cables.size(), 0);
  K.setIdentity(p, p);
  // Factor once so the decompositions own storage of the right size (and a defined state).
  if (p > 0) {
    ldlt.compute(K);
    cod.compute(K);
  }
}

void mb_set_body(const MultibodyModel& m, MbVector& x, int b, const Vec3& p, const Vec3& v,
                 const Quat& q, const Vec3& omega) {
  const int o = m.x_off[b];
  x.segment<3>(o) = p;
  x.segment<3>(o + 3) = v;
  if (m.bodies[b].kind == BodyKind::kRigid) {
    const Quat qn = q.normalized();
    x.segment<4>(o + 6) << qn.w(), qn.x(), qn.y(), qn.z();
    x.segment<3>(o + 10) = omega;
  }
}

Quat mb_attitude(const MultibodyModel& m, const MbVector& x, int b) {
  if (m.bodies[b].kind != BodyKind::kRigid) return Quat::Identity();
  const int o = m.x_off[b] + 6;
  return Quat(x(o), x(o + 1), x(o + 2), x(o + 3)).normalized();
}

Vec3 mb_body_rate(const MultibodyModel& m, const MbVector& x, int b) {
  if (m.bodies[b].kind != BodyKind::kRigid) return Vec3::Zero();
  return x.segment<3>(m.x_off[b] + 10);
}

void mb_kinematics(const MultibodyModel& m, MbWorkspace& ws, const MbVector& x) {
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    const int bi = static_cast<int>(b);
    ws.R[b] = mb_attitude(m, x, bi).toRotationMatrix();
    ws.omega[b] = mb_body_rate(m, x, bi);
  }
  for (std::size_t i = 0; i < m.cables.size(); ++i) {
    const CableSpec& c = m.cables[i];
    CableInfo& ci = ws.cable[i];
    const auto end = [&](int b, const Vec3& r, Vec3& pos, Vec3& vel) {
      const Vec3 rn = m.bodies[b].kind == BodyKind::kRigid ? Vec3(ws.R[b] * r) : Vec3::Zero();
      pos = mb_position(m, x, b) + rn;
      // (4.38): d/dt (R r) = R (omega x r).
      vel = mb_velocity(m, x, b) +
            ws.R[b] * ws.omega[b].cross(m.bodies[b].kind == BodyKind::kRigid ? r : Vec3::Zero());
    };
    Vec3 va, vb;
    end(c.body_a, c.r_a, ci.end_a, va);
    end(c.body_b, c.r_b, ci.end_b, vb);
    // (4.31)-(4.32) and (4.36).
    const Vec3 L = ci.end_a - ci.end_b, Ld = va - vb;
    ci.length = L.norm();
    ci.rate = ci.length > 0 ? L.dot(Ld) / ci.length : 0.0;
  }
}

double elastic_tension(const CableSpec& c, double length, double rate) {
  if (length <= c.length) return 0.0;
  // (7.19) sigma = k (|L| - d), plus damping on the stretch rate; a cable never pushes.
  return std::max(0.0, c.stiffness * (length - c.length) + c.damping * rate);
}

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;

// Constraint-row coefficients of cable c on one of its end bodies along the unit vector u
// (u from end b to end a); sign +1 for end a, -1 for end b. Rotational part r x (R^T u).
Vec6 row_on(const MultibodyModel& m, const MbWorkspace& ws, int b, const Vec3& r, const Vec3& u,
            double sign) {
  Vec6 j = Vec6::Zero();
  j.head<3>() = sign * u;
  if (m.bodies[b].kind == BodyKind::kRigid) j.tail<3>() = sign * r.cross(ws.R[b].transpose() * u);
  return j;
}

double dot_on(const MultibodyModel& m, const Vec6& j, const MbVector& v, int b) {
  return m.bodies[b].kind == BodyKind::kRigid ? j.dot(v.segment<6>(m.v_off[b]))
                                              : j.head<3>().dot(v.segment<3>(m.v_off[b]));
}

void add_on(const MultibodyModel& m, const Vec6& j, double s, MbVector& v, const MbVector& minv,
            int b) {
  const int o = m.v_off[b];
  if (m.bodies[b].kind == BodyKind::kRigid)
    v.segment<6>(o) += s * minv.segment<6>(o).cwiseProduct(j);
  else
    v.segment<3>(o) += s * minv.segment<3>(o).cwiseProduct(j.head<3>());
}

double weighted(const MultibodyModel& m, const Vec6& a, const Vec6& b, const MbVector& minv,
                int body) {
  const int o = m.v_off[body];
  if (m.bodies[body].kind == BodyKind::kRigid) return a.dot(minv.segment<6>(o).cwiseProduct(b));
  return a.head<3>().dot(minv.segment<3>(o).cwiseProduct(b.head<3>()));
}

// K = A M^-1 A^T over the rows in `use` (others: identity rows), exploiting that each row
// touches two bodies.
void assemble_k(const MultibodyModel& m, MbWorkspace& ws, const ActiveSet& use) {
  const int p = static_cast<int>(ws.rigid.size());
  ws.K.setZero();
  for (int i = 0; i < p; ++i) {
    if (!use[ws.rigid[i]]) {
      ws.K(i, i) = 1.0;
      continue;
    }
    const CableSpec& ci = m.cables[ws.rigid[i]];
    for (int j = i; j < p; ++j) {
      if (!use[ws.rigid[j]]) continue;
      const CableSpec& cj = m.cables[ws.rigid[j]];
      double k = 0;
      const Vec6 ai = ws.ja.row(i).transpose(), bi = ws.jb.row(i).transpose();
      const Vec6 aj = ws.ja.row(j).transpose(), bj = ws.jb.row(j).transpose();
      if (ci.body_a == cj.body_a) k += weighted(m, ai, aj, ws.minv, ci.body_a);
      if (ci.body_a == cj.body_b) k += weighted(m, ai, bj, ws.minv, ci.body_a);
      if (ci.body_b == cj.body_a) k += weighted(m, bi, aj, ws.minv, ci.body_b);
      if (ci.body_b == cj.body_b) k += weighted(m, bi, bj, ws.minv, ci.body_b);
      ws.K(i, j) = ws.K(j, i) = k;
    }
  }
}

// Solves K lambda = rhs: LDLT when K is well conditioned, otherwise the minimum-norm
// pseudo-inverse solution (redundant or degenerate constraints), as (4.4) prescribes.
void solve_k(MbWorkspace& ws) {
  ws.ldlt.compute(ws.K);
  bool ok = ws.ldlt.info() == Eigen::Success && ws.ldlt.isPositive();
  if (ok) {
    const auto d = ws.ldlt.vectorD();
    const double dmax = d.cwiseAbs().maxCoeff(), dmin = d.cwiseAbs().minCoeff();
    ok = dmin > 1e-10 * dmax;
  }
  if (ok) {
    ws.lambda = ws.ldlt.solve(ws.rhs);
    return;
  }
  ++ws.fallback_solves;
  ws.cod.setThreshold(1e-10);
  ws.cod.compute(ws.K);
  ws.lambda = ws.cod.solve(ws.rhs);
}

// Rows of the cables in `use` at the current kinematics (unit vector from end b to end a);
// other rows zero.
void set_rows(const MultibodyModel& m, MbWorkspace& ws, const ActiveSet& use) {
  for (std::size_t k = 0; k < ws.rigid.size(); ++k) {
    const int i = ws.rigid[k];
    const Eigen::Index r = static_cast<Eigen::Index>(k);
    ws.ja.row(r).setZero();
    ws.jb.row(r).setZero();
    const CableInfo& ci = ws.cable[i];
    if (!use[i] || ci.length <= 0.0) continue;
    const CableSpec& c = m.cables[i];
    const Vec3 u = (ci.end_a - ci.end_b) / ci.length;
    ws.ja.row(r) = row_on(m, ws, c.body_a, c.r_a, u, 1.0).transpose();
    ws.jb.row(r) = row_on(m, ws, c.body_b, c.r_b, u, -1.0).transpose();
  }
}

// v += M^-1 A^T lambda over the rows in `use`.
void add_rows(const MultibodyModel& m, const MbWorkspace& ws, const ActiveSet& use, MbVector& v) {
  for (std::size_t k = 0; k < ws.rigid.size(); ++k) {
    const int i = ws.rigid[k];
    if (!use[i]) continue;
    const Eigen::Index r = static_cast<Eigen::Index>(k);
    const CableSpec& c = m.cables[i];
    add_on(m, ws.ja.row(r).transpose(), ws.lambda(r), v, ws.minv, c.body_a);
    add_on(m, ws.jb.row(r).transpose(), ws.lambda(r), v, ws.minv, c.body_b);
  }
}

// Generalized velocities nu from the state vector.
void gather_velocities(const MultibodyModel& m, MbWorkspace& ws, const MbVector& x) {
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    const int o = m.v_off[b], xo = m.x_off[b];
    ws.nu.segment<3>(o) = x.segment<3>(xo + 3);
    if (m.bodies[b].kind == BodyKind::kRigid) ws.nu.segment<3>(o + 3) = x.segment<3>(xo + 10);
  }
}

// Velocities back into the state vector.
void scatter_velocities(const MultibodyModel& m, const MbWorkspace& ws, MbVector& x) {
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    const int o = m.v_off[b], xo = m.x_off[b];
    x.segment<3>(xo + 3) = ws.nu.segment<3>(o);
    if (m.bodies[b].kind == BodyKind::kRigid) x.segment<3>(xo + 10) = ws.nu.segment<3>(o + 3);
  }
}

}  // namespace

void mb_derivative(const MultibodyModel& m, MbWorkspace& ws, const MbVector& x,
                   const MbLoads& loads, MbVector& dx, ActiveSet& active, bool select_active) {
  mb_kinematics(m, ws, x);
  // Resting contact: a slack rigid cable at its length (within the drift tolerance) and not
  // shortening faster than taut_rate is offered to the active set again; its multiplier decides
  // below. Otherwise it could only come back through a snap at the end of a step, after a whole
  // step of free flight, and that impulse knocks the other taut cables slack (chatter).
  if (select_active)
    for (int i : ws.rigid)
      if (!active[i] && ws.cable[i].length >= m.cables[i].length - m.taut_gap &&
          ws.cable[i].rate >= -m.taut_rate)
        active[i] = 1;
  const std::size_t nb = m.bodies.size();
  for (std::size_t b = 0; b < nb; ++b) {
    ws.f_tot[b] = loads.force[b];
    ws.t_tot[b] = loads.torque[b];
  }
  // Elastic cables (7.8): force -T u on end a, +T u on end b, with their moments.
  for (std::size_t i = 0; i < m.cables.size(); ++i) {
    const CableSpec& c = m.cables[i];
    if (c.kind != CableKind::kElastic) continue;
    CableInfo& ci = ws.cable[i];
    ci.tension = elastic_tension(c, ci.length, ci.rate);
    ci.active = ci.tension > 0;
    if (ci.tension == 0.0) continue;
    const Vec3 f = ci.tension * (ci.end_b - ci.end_a) / ci.length;
    ws.f_tot[c.body_a] += f;
    ws.f_tot[c.body_b] -= f;
    if (m.bodies[c.body_a].kind == BodyKind::kRigid)
      ws.t_tot[c.body_a] += c.r_a.cross(ws.R[c.body_a].transpose() * f);
    if (m.bodies[c.body_b].kind == BodyKind::kRigid)
      ws.t_tot[c.body_b] -= c.r_b.cross(ws.R[c.body_b].transpose() * f);
  }
  // (4.50) unconstrained accelerations; the gyroscopic term -w x I w in the generalized force.
  for (std::size_t b = 0; b < nb; ++b) {
    const int o = m.v_off[b];
    ws.acc_u.segment<3>(o) = ws.f_tot[b] / m.bodies[b].mass + Vec3(0, 0, m.g);
    if (m.bodies[b].kind == BodyKind::kRigid) {
      const Vec3& w = ws.omega[b];
      const Vec3 Iw = m.bodies[b].inertia.cwiseProduct(w);
      ws.acc_u.segment<3>(o + 3) = (ws.t_tot[b] - w.cross(Iw)).cwiseQuotient(m.bodies[b].inertia);
      ws.nu.segment<3>(o + 3) = w;
    }
    ws.nu.segment<3>(o) = mb_velocity(m, x, static_cast<int>(b));
  }
  // Rows A_i and b_i of the rigid cables (4.46)-(4.48), normalized by 2 |L_i| and written for
  // g_i = |L_i| - d_i (derived: docs/seed-notes.md).
  const int p = static_cast<int>(ws.rigid.size());
  for (int k = 0; k < p; ++k) {
    const int i = ws.rigid[k];
    const CableSpec& c = m.cables[i];
    CableInfo& ci = ws.cable[i];
    ci.tension = 0.0;
    ci.active = active[i] != 0;
    ws.ja.row(k).setZero();
    ws.jb.row(k).setZero();
    ws.rhs(k) = 0.0;
    if (!active[i] || ci.length <= 0.0) continue;
    const Vec3 L = ci.end_a - ci.end_b, u = L / ci.length;
    const Vec6 ja = row_on(m, ws, c.body_a, c.r_a, u, 1.0);
    const Vec6 jb = row_on(m, ws, c.body_b, c.r_b, u, -1.0);
    ws.ja.row(k) = ja.transpose();
    ws.jb.row(k) = jb.transpose();
    // Velocity-product terms: Upsilon = R (w x (w x r)) of (4.41), and |L'|^2 - (u.L')^2.
    const auto ups = [&](int b, const Vec3& r) {
      if (m.bodies[b].kind != BodyKind::kRigid) return Vec3(Vec3::Zero());
      const Vec3& w = ws.omega[b];
      return Vec3(ws.R[b] * w.cross(w.cross(r)));
    };
    const Vec3 va =
        mb_velocity(m, x, c.body_a) + (m.bodies[c.body_a].kind == BodyKind::kRigid
                                           ? Vec3(ws.R[c.body_a] * ws.omega[c.body_a].cross(c.r_a))
                                           : Vec3::Zero());
    const Vec3 vb =
        mb_velocity(m, x, c.body_b) + (m.bodies[c.body_b].kind == BodyKind::kRigid
                                           ? Vec3(ws.R[c.body_b] * ws.omega[c.body_b].cross(c.r_b))
                                           : Vec3::Zero());
    const Vec3 Ld = va - vb;
    double bi = -(Ld.squaredNorm() - ci.rate * ci.rate) / ci.length -
                u.dot(ups(c.body_a, c.r_a) - ups(c.body_b, c.r_b));
    if (m.stabilization.enabled) {
      const double al = m.stabilization.alpha, be = m.stabilization.beta;
      bi += -2.0 * al * ci.rate - be * be * (ci.length - c.length);
    }
    // b - A q''_u.
    ws.rhs(k) = bi - dot_on(m, ja, ws.acc_u, c.body_a) - dot_on(m, jb, ws.acc_u, c.body_b);
  }
  // (4.51): q'' = q''_u + M^-1 A^T (A M^-1 A^T)^+ (b - A q''_u), with the active set.
  ws.acc = ws.acc_u;
  if (p > 0) {
    for (int iter = 0; iter <= p; ++iter) {
      assemble_k(m, ws, active);
      solve_k(ws);
      if (!select_active) break;
      // Tension T = -lambda (a row pulls end a along -u); drop the most pushing cable.
      int worst = -1;
      double worst_t = -1e-9;
      for (int k = 0; k < p; ++k) {
        const int i = ws.rigid[k];
        if (active[i] && -ws.lambda(k) < worst_t) worst_t = -ws.lambda(k), worst = k;
      }
      if (worst < 0) break;
      active[ws.rigid[worst]] = 0;
      ws.ja.row(worst).setZero();
      ws.jb.row(worst).setZero();
      ws.rhs(worst) = 0.0;
      ws.cable[ws.rigid[worst]].active = false;
    }
    add_rows(m, ws, active, ws.acc);
    for (int k = 0; k < p; ++k)
      if (active[ws.rigid[k]]) ws.cable[ws.rigid[k]].tension = std::max(0.0, -ws.lambda(k));
  }
  // State derivative.
  for (std::size_t b = 0; b < nb; ++b) {
    const int o = m.x_off[b], v = m.v_off[b];
    dx.segment<3>(o) = x.segment<3>(o + 3);
    dx.segment<3>(o + 3) = ws.acc.segment<3>(v);
    if (m.bodies[b].kind == BodyKind::kRigid) {
      dx.segment<4>(o + 6) = quat_derivative(x.segment<4>(o + 6), ws.omega[b]);
      dx.segment<3>(o + 10) = ws.acc.segment<3>(v + 3);
    }
  }
}

ActiveSet mb_initial_active(const MultibodyModel& m, const std::vector<bool>& slack) {
  ActiveSet a(m.cables.size(), 0);
  for (std::size_t i = 0; i < m.cables.size(); ++i)
    a[i] = m.cables[i].kind == CableKind::kRigid && !(i < slack.size() && slack[i]);
  return a;
}

namespace {

// rhs_k = target_k - A_k nu for the rows in `use` (0 elsewhere).
void velocity_residual(const MultibodyModel& m, MbWorkspace& ws, const ActiveSet& use,
                       const Eigen::VectorXd& target) {
  for (std::size_t k = 0; k < ws.rigid.size(); ++k) {
    const int i = ws.rigid[k];
    const Eigen::Index r = static_cast<Eigen::Index>(k);
    const CableSpec& c = m.cables[i];
    ws.rhs(r) = use[i] ? target(r) - dot_on(m, ws.ja.row(r).transpose(), ws.nu, c.body_a) -
                             dot_on(m, ws.jb.row(r).transpose(), ws.nu, c.body_b)
                       : 0.0;
  }
}

}  // namespace

int mb_resolve_taut(const MultibodyModel& m, MbWorkspace& ws, MbVector& x, ActiveSet& active) {
  mb_kinematics(m, ws, x);
  for (CableInfo& ci : ws.cable) ci.impulse = 0.0;
  const int p = static_cast<int>(ws.rigid.size());
  // Newly taut: slack rigid cables now at or beyond their length and still separating.
  ActiveSet& use = ws.use;
  std::copy(active.begin(), active.end(), use.begin());
  Eigen::VectorXd& target = ws.target;
  int snapped = 0;
  for (int k = 0; k < p; ++k) {
    const int i = ws.rigid[k];
    const CableInfo& ci = ws.cable[i];
    const bool fresh = !active[i] && ci.length >= m.cables[i].length && ci.rate > 0;
    if (fresh) use[i] = 1, ++snapped;
    // Restitution law on the along-cable rate: after = -e before; taut cables stay rigid.
    target(k) = fresh ? -m.cables[i].restitution * ci.rate : 0.0;
  }
  if (snapped == 0) return 0;
  gather_velocities(m, ws, x);
  set_rows(m, ws, use);
  // Impulses mu with (A M^-1 A^T) mu = target - A nu; a pushing impulse (mu > 0) is dropped.
  for (int iter = 0; iter <= p; ++iter) {
    velocity_residual(m, ws, use, target);
    assemble_k(m, ws, use);
    solve_k(ws);
    int worst = -1;
    double worst_mu = 1e-12;
    for (int k = 0; k < p; ++k)
      if (use[ws.rigid[k]] && ws.lambda(k) > worst_mu) worst_mu = ws.lambda(k), worst = k;
    if (worst < 0) break;
    use[ws.rigid[worst]] = 0;
    ws.ja.row(worst).setZero();
    ws.jb.row(worst).setZero();
  }
  add_rows(m, ws, use, ws.nu);
  for (int k = 0; k < p; ++k)
    if (use[ws.rigid[k]]) ws.cable[ws.rigid[k]].impulse = std::max(0.0, -ws.lambda(k));
  // Position projection onto |L_i| = d_i (one Gauss-Newton step, mass weighted).
  for (int k = 0; k < p; ++k) {
    const int i = ws.rigid[k];
    ws.rhs(k) = use[i] ? -(ws.cable[i].length - m.cables[i].length) : 0.0;
  }
  assemble_k(m, ws, use);
  solve_k(ws);
  // In its own buffer: ws.acc keeps the accelerations of the last evaluation (the IMU reads it).
  ws.dq.setZero();
  add_rows(m, ws, use, ws.dq);
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    const int o = m.v_off[b], xo = m.x_off[b];
    x.segment<3>(xo) += ws.dq.segment<3>(o);
    if (m.bodies[b].kind == BodyKind::kRigid) {
      const Quat q1 =
          quat_integrate(mb_attitude(m, x, static_cast<int>(b)), ws.dq.segment<3>(o + 3), 1.0);
      x.segment<4>(xo + 6) << q1.w(), q1.x(), q1.y(), q1.z();
    }
  }
  scatter_velocities(m, ws, x);
  std::copy(use.begin(), use.end(), active.begin());
  return snapped;
}

void mb_project_velocities(const MultibodyModel& m, MbWorkspace& ws, MbVector& x,
                           const ActiveSet& active) {
  mb_kinematics(m, ws, x);
  if (ws.rigid.empty()) return;
  gather_velocities(m, ws, x);
  // nu <- nu - M^-1 A^T (A M^-1 A^T)^+ A nu over the taut cables.
  set_rows(m, ws, active);
  ws.target.setZero();
  velocity_residual(m, ws, active, ws.target);
  assemble_k(m, ws, active);
  solve_k(ws);
  add_rows(m, ws, active, ws.nu);
  scatter_velocities(m, ws, x);
}

double mb_energy(const MultibodyModel& m, const MbVector& x) {
  double e = 0;
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    const int bi = static_cast<int>(b);
    const BodySpec& s = m.bodies[b];
    e += 0.5 * s.mass * mb_velocity(m, x, bi).squaredNorm() -
         s.mass * m.g * mb_position(m, x, bi).z();
    if (s.kind == BodyKind::kRigid) {
      const Vec3 w = mb_body_rate(m, x, bi);
      e += 0.5 * w.dot(s.inertia.cwiseProduct(w));
    }
  }
  return e;
}

}  // namespace slung
