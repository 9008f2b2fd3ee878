// Fixed-wing UAV for the net recovery of Chapter 8: a point-mass model with first-order airspeed,
// bank and flight-path responses, and an autopilot (L1 lateral guidance on straight legs,
// altitude and airspeed loops) that flies the rectangular pattern of Figure 8.13.
//
// Frames and units: positions and velocities in {n} (North-East-Down, m, m/s); altitude h = -z;
// angles in rad. chi is the heading of the air-relative velocity (the air course), measured from
// North toward East; gamma is the air-relative flight-path angle (positive climbing); phi is the
// bank angle (positive right wing down, turning right). Ground velocity = air velocity + wind.
//
// The thesis treats the fixed-wing autopilot as a black box (Section 8.3.1, "thoroughly
// addressed in the literature [12]"); the model here is the standard guidance-level model of
// Beard and McLain [12] with the L1 law of Park, Deyst and How (2004). Numbers from Section 8.5:
// cruise 16 m/s at 40 m, the landing leg at about 10 m and 12 m/s.
#pragma once

#include <array>

#include "slung/math/rotation.hpp"

namespace slung {

struct FixedWingParams {
  double g = 9.81;             // m/s^2
  double tau_airspeed = 1.5;   // s, first-order airspeed response
  double tau_bank = 0.3;       // s, first-order bank response
  double tau_gamma = 0.5;      // s, first-order flight-path-angle response
  double bank_max = 0.61;      // rad (35 deg), bank command limit
  double gamma_max = 0.26;     // rad (15 deg), flight-path-angle command limit
  double airspeed_min = 10.0;  // m/s (stall margin)
  double airspeed_max = 22.0;  // m/s
};

struct FixedWingState {
  Vec3 p = Vec3::Zero();   // m, position in {n}
  double airspeed = 16.0;  // V, m/s
  double chi = 0.0;        // rad, heading of the air-relative velocity
  double gamma = 0.0;      // rad, air-relative flight-path angle (climb positive)
  double phi = 0.0;        // rad, bank angle
};

// Autopilot output, held over one model step.
struct FixedWingCommand {
  double airspeed = 16.0;   // m/s
  double bank = 0.0;        // rad (clamped to +/- bank_max by the model)
  double climb_rate = 0.0;  // m/s, h' = -z' (clamped through gamma_max by the model)
};

// Air-relative velocity in {n}: V [cos g cos chi, cos g sin chi, -sin g].
Vec3 fixed_wing_air_velocity(const FixedWingState& s);

// Ground velocity in {n}: air velocity + wind (wind in {n}, m/s).
inline Vec3 fixed_wing_ground_velocity(const FixedWingState& s, const Vec3& wind_n) {
  return fixed_wing_air_velocity(s) + wind_n;
}

// Advances the point-mass model by dt (s) with RK4; command and wind held over the step.
//   V'     = (V_c - V) / tau_V,            V_c clamped to [airspeed_min, airspeed_max]
//   phi'   = (phi_c - phi) / tau_phi,      phi_c clamped to +/- bank_max
//   gamma' = (gamma_c - gamma) / tau_gamma, gamma_c = asin(h'_c / V) clamped to +/- gamma_max
//   chi'   = g tan(phi) / V                (coordinated turn)
//   p'     = air velocity + wind
void fixed_wing_step(const FixedWingParams& prm, FixedWingState& s, const FixedWingCommand& cmd,
                     const Vec3& wind_n, double dt);

// Steady coordinated-turn radius (air-relative) at airspeed V and bank phi: V^2 / (g tan phi).
inline double fixed_wing_turn_radius(double airspeed, double bank, double g = 9.81) {
  return airspeed * airspeed / (g * std::tan(std::abs(bank)));
}

// ---- Flight plan ---------------------------------------------------------------------------

// A straight leg of the pattern, flown from start to end (horizontal points in {n}; their z is
// ignored) at the given altitude (m above the {n} origin) and airspeed.
struct FlightLeg {
  Vec3 start = Vec3::Zero();
  Vec3 end = Vec3::Zero();
  double altitude = 40.0;  // m, h = -z
  double airspeed = 16.0;  // m/s
};

inline constexpr int kMaxFlightLegs = 8;

// A closed pattern of legs (leg i ends where leg i+1 starts; the last closes on the first).
struct FlightPattern {
  std::array<FlightLeg, kMaxFlightLegs> legs{};
  int count = 0;
  int landing_leg = 0;  // index of the leg the virtual runway is aligned with
};

// Rectangle of Figure 8.13. The landing leg is one long side: it starts at landing_start and
// runs along landing_heading for length; the pattern turns to the turn_right side (width away)
// and comes back on the other long side. The landing leg is flown at landing_altitude and
// landing_airspeed, every other leg at the cruise values (Section 8.5: 10 m / 12 m/s and
// 40 m / 16 m/s).
struct RectanglePatternSpec {
  Vec3 landing_start = Vec3::Zero();  // m, {n} (z ignored)
  double landing_heading = 0.0;       // rad from North
  double length = 700.0;              // m, long sides
  double width = 200.0;               // m, short sides
  bool turn_right = false;            // side of the landing leg the rest of the pattern is on
  double cruise_altitude = 40.0;      // m
  double cruise_airspeed = 16.0;      // m/s
  double landing_altitude = 10.0;     // m
  double landing_airspeed = 12.0;     // m/s
};

// Builds the four-leg rectangle; landing_leg = 0.
FlightPattern rectangular_pattern(const RectanglePatternSpec& spec);

// The landing leg (start and end in {n}, z = -altitude), for aligning the virtual runway.
struct LegEnds {
  Vec3 start = Vec3::Zero();
  Vec3 end = Vec3::Zero();
};
LegEnds landing_leg(const FlightPattern& pattern);

// ---- Autopilot -----------------------------------------------------------------------------

struct FixedWingAutopilotParams {
  double g = 9.81;                // m/s^2
  double l1_period = 12.0;        // s, L1 period T (Park/Deyst/How; ArduPilot NAVL1_PERIOD)
  double l1_damping = 0.75;       // L1 damping zeta
  double l1_min = 15.0;           // m, lower bound on the L1 distance
  double bank_max = 0.61;         // rad
  double k_altitude = 0.4;        // 1/s, altitude error -> climb-rate command
  double climb_rate_max = 3.0;    // m/s
  double sink_rate_max = 2.5;     // m/s
  double switch_distance = 40.0;  // m before a leg's end at which the next leg is taken
};

struct FixedWingAutopilotState {
  int leg = 0;  // index of the active leg
};

// What the autopilot navigates on: the on-board (code-GPS) estimate, not the truth.
struct FixedWingNavEstimate {
  Vec3 p = Vec3::Zero();         // m, {n}
  Vec3 v_ground = Vec3::Zero();  // m/s, {n}
};

// Cross-track error of a horizontal position to a leg (m, positive to the right of the leg
// direction) and along-track distance from the leg start (m).
struct LegErrors {
  double cross_track = 0.0;
  double along_track = 0.0;
  double length = 0.0;
};
LegErrors leg_errors(const FlightLeg& leg, const Vec3& p_n);

// L1 lateral acceleration command on a straight leg (m/s^2, positive to the right):
// a = 2 |v|^2 / L1 sin(eta), eta the angle from the ground velocity to the line to the point
// on the leg L1 ahead; L1 = T zeta |v| / pi (bounded below by l1_min).
double l1_lateral_acceleration(const FixedWingAutopilotParams& prm, const FlightLeg& leg,
                               const FixedWingNavEstimate& nav);

// One autopilot update: switches legs, then L1 bank (phi_c = atan(a / g)), the altitude loop
// (climb rate from the altitude error, limited) and the leg's airspeed.
FixedWingCommand fixed_wing_autopilot(const FixedWingAutopilotParams& prm,
                                      const FlightPattern& pattern, FixedWingAutopilotState& st,
                                      const FixedWingNavEstimate& nav);

}  // namespace slung
