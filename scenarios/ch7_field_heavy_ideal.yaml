# Thesis Section 7.7 (field trial, Table 7.1): Design 2 flown on three 2.2 kg hexacopters in a
# 5 m equilateral triangle (the formation they took off in) carrying a 2.2 kg load on 5 m
# ropes, in a gusty 4-6 m/s side wind (mean 5 m/s along east, Dryden turbulence and 1-cosine
# gusts) that also acts on the load. Scripted operator mission: climb, accelerate north to
# 2 m/s, transit, stop. Attitude autopilot, 30 Hz formation controller, link gain 0.65 and
# the bias estimate saturated at 8 N (the trial's too-low anti-windup limit).
name: ch7_field_heavy_ideal
description: "Ch. 7 field trial (Table 7.1): 3 x 2.2 kg, 2.2 kg load, gusty side wind, scripted mission"
model: multibody
sim:
  duration: 70
  dt: 0.001
  seed: 1
uavs:
  - mass: 2.2
    autopilot: {mode: attitude, bandwidth: 8, damping: 0.9, tilt_max_deg: 30}
    drag: {quadratic: 0.06}
    initial: {p: [1.767625397874845e-16, 2.886751345948129, -3]}
  - mass: 2.2
    autopilot: {mode: attitude, bandwidth: 8, damping: 0.9, tilt_max_deg: 30}
    drag: {quadratic: 0.06}
    initial: {p: [-2.500000000000001, -1.4433756729740637, -3]}
  - mass: 2.2
    autopilot: {mode: attitude, bandwidth: 8, damping: 0.9, tilt_max_deg: 30}
    drag: {quadratic: 0.06}
    initial: {p: [2.4999999999999996, -1.4433756729740659, -3]}
load:
  kind: point
  mass: 2.2
  drag: {quadratic: 0.05}
  initial: {p: [0, 0, 1.0824829046386295]}
cables:
  - {from: uav1, to: load, length: 5.0, kind: rigid}
  - {from: uav2, to: load, length: 5.0, kind: rigid}
  - {from: uav3, to: load, length: 5.0, kind: rigid}
wind:
  mean: [0, 5, 0]
  gusts:
    - {start: 25, duration: 3, amplitude: [0, 1.5, 0]}
    - {start: 45, duration: 2, amplitude: [0, -1.0, 0]}
  dryden: {enabled: true, sigma: [0.6, 0.6, 0.3], length: [60, 60, 20], airspeed: 5}
sensors:
  period: 0.001
controller:
  type: passivity
  design: 2
  period: 0.033
  graph: {type: complete}
  gains: {kappa: [0.65, 0.65, 0.65], k: 4, Gamma: [0.5, 0.5, 0.5], Lambda: [1, 1, 1]}
  saturation: {enabled: true, theta_max: 8}
  mission:
    accel_max: 0.5
    segments:
      - {t: 0, v: [0, 0, -1]}
      - {t: 7, v: [0, 0, 0]}
      - {t: 12, v: [2, 0, 0]}
      - {t: 45, v: [0, 0, 0]}
log:
  rate_hz: 50
