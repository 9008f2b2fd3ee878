name: ch8_fault_link_pair
description: "Ch. 8 net recovery: only the uav1-uav2 link goes silent during start (the fixed-wing is still heard)"
model: recovery
sim: {duration: 32, dt: 0.002, seed: 1}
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
  gusts:
    - {start: 8, duration: 3, amplitude: [-1.5, 1.0, 0]}
    - {start: 21, duration: 2, amplitude: [-1.0, -1.0, 0]}
  dryden: {enabled: true, sigma: [0.4, 0.4, 0.2], airspeed: 8}
controller: {period: 0.02}
log: {rate_hz: 50}
faults:
  - {type: link, t: 17.0, pair: uav1-uav2, duration: 3.0}
