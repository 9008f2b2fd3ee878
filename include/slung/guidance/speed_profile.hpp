// Chapter 6 speed profile v_L(gamma) along a path parameterised by arc length gamma (m):
// acceleration, constant speed, deceleration and stop, each transition a fifth-order Bernstein
// polynomial (6.57)-(6.60), so v_L is C2 in gamma. Speeds in m/s; derivatives with respect to
// gamma (1/s, 1/(m s), ...).
#pragma once

#include <cmath>

namespace slung {

struct SpeedProfileParams {
  double v0 = 0.5;           // speed at gamma <= 0 (m/s)
  double v_max = 3.0;        // cruise speed (m/s)
  double v_end = 0.0;        // speed after the deceleration (m/s); 0 = stop
  double accel_end = 1.0;    // gamma where the acceleration ends (m), > 0
  double decel_start = 2.0;  // gamma where the deceleration starts (m), >= accel_end
  double stop = 3.0;         // gamma where the deceleration ends (m), > decel_start
};

enum class SpeedPhase { kAccelerate, kConstant, kDecelerate, kStop };

// (6.58) Bernstein basis b_k^n(tau) = C(n, k) (1 - tau)^(n - k) tau^k.
template <class T>
T bernstein(int n, int k, const T& tau) {
  if (k < 0 || k > n) return T(0.0);
  double c = 1.0;
  for (int i = 1; i <= k; ++i) c = c * static_cast<double>(n - k + i) / static_cast<double>(i);
  T r = T(c);
  const T one_minus = T(1.0) - tau;
  for (int i = 0; i < n - k; ++i) r = r * one_minus;
  for (int i = 0; i < k; ++i) r = r * tau;
  return r;
}

// One Bernstein transition from V0 to Vf over gamma in [0, T]: (6.57) value and (6.59) slope.
// Generic in the scalar so that automatic differentiation can take further derivatives.
template <class T>
void bernstein_transition(double V0, double Vf, double span, const T& gamma, T& v, T& v_g) {
  const T tau = gamma / span;
  v = T(0.0);
  for (int k = 0; k <= 2; ++k) v = v + V0 * bernstein(5, k, tau);
  for (int k = 3; k <= 5; ++k) v = v + Vf * bernstein(5, k, tau);
  v_g = (5.0 / span) * (Vf - V0) * bernstein(4, 2, tau);
}

inline SpeedPhase speed_phase(const SpeedProfileParams& p, double gamma) {
  if (gamma < p.accel_end) return SpeedPhase::kAccelerate;
  if (gamma < p.decel_start) return SpeedPhase::kConstant;
  if (gamma < p.stop) return SpeedPhase::kDecelerate;
  return SpeedPhase::kStop;
}

// v_L and dv_L/dgamma of the four-phase profile at gamma, in any scalar type whose value can be
// read with value_of(). Before gamma = 0 the speed is v0; after the stop it is v_end.
template <class T, class ValueOf>
void speed_profile_t(const SpeedProfileParams& p, const T& gamma, T& v, T& v_g, ValueOf value_of) {
  const double g = value_of(gamma);
  if (g <= 0.0) {
    v = T(p.v0);
    v_g = T(0.0);
  } else if (g < p.accel_end) {
    bernstein_transition(p.v0, p.v_max, p.accel_end, gamma, v, v_g);
  } else if (g < p.decel_start) {
    v = T(p.v_max);
    v_g = T(0.0);
  } else if (g < p.stop) {
    bernstein_transition(p.v_max, p.v_end, p.stop - p.decel_start, T(gamma - p.decel_start), v,
                         v_g);
  } else {
    v = T(p.v_end);
    v_g = T(0.0);
  }
}

struct SpeedSample {
  double v = 0.0;     // v_L (m/s)
  double v_g = 0.0;   // dv_L/dgamma (1/s), (6.59)
  double v_gg = 0.0;  // d2v_L/dgamma2 (1/(m s)), (6.60)
  SpeedPhase phase = SpeedPhase::kAccelerate;
};

// The profile and its first two derivatives in closed form (6.57)-(6.60).
SpeedSample speed_profile(const SpeedProfileParams& p, double gamma);

// An empty string when the phases are ordered and the speeds valid, else why not.
const char* speed_profile_error(const SpeedProfileParams& p);

}  // namespace slung
