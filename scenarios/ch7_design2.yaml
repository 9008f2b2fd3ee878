# Thesis Section 7.6: Design 2 (Section 7.5): internal feedback (7.50) with the formation
# feed-forward Gamma u and its derivative, adaptive estimate (7.51) of the unknown force from
# the load and the wind, formation law (7.34)-(7.37); the Section 7.4 case with a 1 m/s mission
# velocity along x.
name: ch7_design2
description: "Ch. 7 Design 2: formation feed-forward + adaptive estimate, 1 m/s mission velocity"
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
  design: 2
  period: 0.01
  graph: {type: complete}
  desired:
    - {p: [0, 0, 0]}
    - {p: [2, 0, 0]}
    - {p: [1, 1.7320508075688772, 0]}
  gains: {kappa: [8, 8, 8], k: 4, Gamma: [0.1, 0.1, 0.1], Lambda: [2, 2, 2]}
  mission:
    accel_max: 0.5
    segments:
      - {t: 0, v: [1, 0, 0]}
log:
  rate_hz: 50
