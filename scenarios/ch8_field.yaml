# Thesis Section 8.5, the net-recovery trials as flown in December 2016 (issue 14.6): five
# attempts, four caught; the fifth, "excessive lateral movements and a structural weak point in
# the net caused only the wing to make contact", most likely a strong gust just before impact.
# One attempt = one pass of the landing leg (45 s): a sweep over seeds is a series of attempts.
# - The day: "3-4 m/s wind with stronger gusts" (SEED-NOTES): a 3.5 m/s headwind; seeded
#   1-cosine gusts (one every 15 s on average, 1-3 s long, up to 2 m/s along and across the
#   runway, 0.5 m/s vertical: ASSUMED, "stronger gusts" has no number); Dryden turbulence of
#   MIL-F-8785C at low altitude for a 3.5 m/s wind at 20 ft (sigma_w = 0.1 W20 = 0.35 m/s,
#   sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4 = 0.66 m/s at h = 10 m).
# - The fixed-wing (Section 8.4, ~1.5 kg, cruise 16 m/s): its autopilot on code GPS (metre-level,
#   wandering bias, Figure 8.15), the Figure 8.13 pattern at 40 m, the landing leg at 10 m and
#   12 m/s; it broadcasts its RTK state.
# - The multirotors on the platform of Section 8.4.4: RTK at 10 Hz "available with a total
#   delay of approx. 200 ms", handled by "a simple forward extrapolation with the RTK velocity"
#   (SEED-NOTES, the 2017 on-board code: nav.mode extrapolate; no Chapter 9 fusion); Pixhawk
#   telemetry at 25 Hz with at most 30 ms latency; IMU; the Ubiquiti TDMA radio (constant
#   transfer delay: 30 ms, 5 ms slot per node, ASSUMED numbers).
# - The net as built (catch.model mesh) with its weak point: rods at the top and bottom only, so
#   a nose crossing within 0.5 m of a free side edge meets loose mesh with the wing only and does
#   not latch (catch.edge_margin 0.5: ASSUMED, about a third of a 1.5 m hobby-plane span).
# - The formation's link gain kappa 0.65, the on-board configuration's (SEED-NOTES): with the
#   simulation's kappa 8 of ch8_recovery the 200 ms loop oscillates until the cables snap.
# - The along-track profile open loop, as the thesis designed it (coordinator.along_gain 0, the
#   default). The formation's velocity and bias loop at k 4, Lambda 2 (the Chapter 7 defaults),
#   below Section 8.4.5's "higher bandwidth than the cross-track coordination controller" that
#   ch8_recovery's defaults follow (k 15, Lambda 22.5): at that bandwidth the 200 ms RTK velocity
#   makes the formation ring and the attempt is retried; with the autopilot's velocity instead
#   (sensors.nav.velocity autopilot) it catches, but its 25 Hz noise times k = 15 reaches the
#   airframe as thrust jumps (slung's rotors have no spin-up lag), 11 % of the weight at the 99th
#   percentile in check-run --newton. So the formation trails the open-loop profile here
#   (Delta theta_hat / Lambda; docs/seed-notes.md, Ch. 8).
name: ch8_field
description: "Ch. 8 net-recovery trial as flown (Dec 2016): gusty 3.5 m/s wind, code-GPS fixed-wing, RTK 200 ms extrapolated, TDMA, net weak point"
model: recovery
sim: {duration: 45, dt: 0.002, seed: 1}
uav:
  mass: 2.2
  inertia: [0.03, 0.03, 0.05]
  thrust_max: 50
  drag: {quadratic: 0.06}
  autopilot: {bandwidth: 12, damping: 0.9, tilt_max_deg: 35}
  angular_damping: 0.02
net: {width: 5, height: 3, mass: 0.6, cable_length: 3, drag: {quadratic: 0.05}}
fixed_wing:
  mass: 1.5
  pattern: {start: [0, 0, 0], heading_deg: 0, length: 500, width: 150, landing_altitude: 10,
            landing_airspeed: 12, cruise_altitude: 40, cruise_airspeed: 16}
  initial: {distance: 220, offset: 0}
runway: {recovery_fraction: 0.7, r_c: 40, length: 200, fence: {width: 20, height: 10}}
wind:
  mean: [-3.5, 0, 0]
  random_gusts: {rate: 0.0667, amplitude: [2.0, 2.0, 0.5], duration_min: 1, duration_max: 3}
  dryden: {enabled: true, sigma: [0.66, 0.66, 0.35], airspeed: 8}
sensors:
  profile: onboard
  telemetry: {period: 0.04, latency: 0.03}
  nav: {mode: extrapolate}
network: {latency: 0.03, slot: 0.005}
catch: {edge_margin: 0.5}
formation: {kappa: [0.65, 0.65, 0.65], k: 4, Lambda: [2, 2, 2]}
controller: {period: 0.02}
log: {rate_hz: 50}
