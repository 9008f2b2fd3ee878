# Thesis Section 3.6 / Table 3.1: a 20 m horizontal step in unknown constant wind,
# backstepping tracking with integral action (3.57), (3.59), (3.49), no swing damping.
name: ch3_step
description: "Ch. 3 single lift: 20 m step in constant wind, no swing damping (Table 3.1)"
sim:
  duration: 40
  dt: 0.001
  integrator: rk4
  seed: 1
uav:
  mass: 2.5
  autopilot:
    mode: attitude
    bandwidth: 12
    damping: 0.9
    tilt_max_deg: 35
  drag: {quadratic: 0.06}
  initial: {p: [0, 0, -10]}
load:
  mass: 0.25
  length: 4.2
  damping: 0.02
  drag: {quadratic: 0.0}  # (3.29): the unknown wind force acts on the multirotor only
wind:
  mean: [1.5, 3.0, 0]
controller:
  type: backstepping
  period: 0.01
  reference: {omega: 2.5, zeta: 1.5, v_max: 4, a_max: 7, j_max: 10}
  trajectory:
    type: waypoints
    waypoints:
      - {p: [20, 0, -10]}
log:
  rate_hz: 100
