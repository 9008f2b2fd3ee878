#include "slung/guidance/speed_profile.hpp"

namespace slung {

namespace {

// (6.57), (6.59), (6.60) for one transition from V0 to Vf over [0, span].
void transition(double V0, double Vf, double span, double gamma, SpeedSample& s) {
  bernstein_transition(V0, Vf, span, gamma, s.v, s.v_g);
  const double tau = gamma / span;
  s.v_gg = 20.0 / (span * span) * (Vf - V0) * (bernstein(3, 1, tau) - bernstein(3, 2, tau));
}

}  // namespace

SpeedSample speed_profile(const SpeedProfileParams& p, double gamma) {
  SpeedSample s;
  s.phase = speed_phase(p, gamma);
  switch (s.phase) {
    case SpeedPhase::kAccelerate:
      if (gamma <= 0.0)
        s.v = p.v0;
      else
        transition(p.v0, p.v_max, p.accel_end, gamma, s);
      break;
    case SpeedPhase::kConstant:
      s.v = p.v_max;
      break;
    case SpeedPhase::kDecelerate:
      transition(p.v_max, p.v_end, p.stop - p.decel_start, gamma - p.decel_start, s);
      break;
    case SpeedPhase::kStop:
      s.v = p.v_end;
      break;
  }
  return s;
}

const char* speed_profile_error(const SpeedProfileParams& p) {
  if (!(p.accel_end > 0.0)) return "accel_end must be > 0";
  if (!(p.decel_start >= p.accel_end)) return "decel_start must be >= accel_end";
  if (!(p.stop > p.decel_start)) return "stop must be > decel_start";
  if (!(p.v0 >= 0.0) || !(p.v_max > 0.0) || !(p.v_end >= 0.0))
    return "speeds must be >= 0 (v_max > 0)";
  return "";
}

}  // namespace slung
