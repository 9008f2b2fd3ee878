# Thesis Section 3.8.2: a figure-8-like trajectory after a 20 s hover, in constant wind,
# tracking only (no swing damping).
name: ch3_figure8
description: "Ch. 3 single lift: 20 s hover, then a figure-8, no swing damping"
sim:
  duration: 70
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
    type: figure8
    figure8: {center: [0, 0, -10], a: 15, b: 15, period: 30, start: 20, laps: 1}
log:
  rate_hz: 100
