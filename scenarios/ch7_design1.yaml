# Thesis Section 7.4: passivity-based formation control, Design 1 (Section 7.3): internal
# feedback (7.9)-(7.10) with the integral state delta, linear formation springs (7.18) with
# k = 8, the load on elastic cables (7.19) with gamma = 100 N/m and L = 2 m. Three 2 kg
# multirotors, a 3 kg load, a constant 4 m/s wind along x on the multirotors, Delta = 2 m
# triangle, initial positions (0,0,0), (3,0,0), (0,1,0) (here 10 m up), v_d = 0.
name: ch7_design1
description: "Ch. 7 Design 1: 3 multirotors, unknown 3 kg load on spring cables, 4 m/s wind"
model: multibody
sim:
  duration: 80
  dt: 0.001
uavs:
  - {mass: 2, autopilot: {mode: ideal}, drag: {quadratic: 0.06}, initial: {p: [0, 0, -10]}}
  - {mass: 2, autopilot: {mode: ideal}, drag: {quadratic: 0.06}, initial: {p: [3, 0, -10]}}
  - {mass: 2, autopilot: {mode: ideal}, drag: {quadratic: 0.06}, initial: {p: [0, 1, -10]}}
load:
  kind: point
  mass: 3
  initial: {p: [1, 0.3333333333333333, -7.9]}
cables:
  - {from: uav1, to: load, length: 2, kind: elastic, stiffness: 100, damping: 0}
  - {from: uav2, to: load, length: 2, kind: elastic, stiffness: 100, damping: 0}
  - {from: uav3, to: load, length: 2, kind: elastic, stiffness: 100, damping: 0}
wind:
  mean: [4, 0, 0]
controller:
  type: passivity
  design: 1
  period: 0.01
  graph: {type: complete}
  desired:
    - {p: [0, 0, 0]}
    - {p: [2, 0, 0]}
    - {p: [1, 1.7320508075688772, 0]}
  gains: {kappa: [8, 8, 8], k_v: 1, k_delta: 1}
log:
  rate_hz: 50
