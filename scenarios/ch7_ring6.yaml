# Design 2 (Section 7.5) beyond the thesis' three vehicles: six multirotors on a ring graph
# (each talks to its two neighbours only) carrying one 4 kg load on 4 m ropes in a 3 m/s wind,
# starting 0.5 m off their formation, then transiting at 1 m/s.
name: ch7_ring6
description: "Ch. 7 Design 2: six multirotors on a ring graph carrying one 4 kg load"
model: multibody
sim:
  duration: 80
  dt: 0.001
uavs:
  - {mass: 2.2, autopilot: {mode: attitude}, drag: {quadratic: 0.06}, initial: {p: [3.0, 0.0, -10]}}
  - {mass: 2.2, autopilot: {mode: attitude}, drag: {quadratic: 0.06}, initial: {p: [1.5000000000000004, 2.598076211353316, -10]}}
  - {mass: 2.2, autopilot: {mode: attitude}, drag: {quadratic: 0.06}, initial: {p: [-1.4999999999999993, 2.598076211353316, -10]}}
  - {mass: 2.2, autopilot: {mode: attitude}, drag: {quadratic: 0.06}, initial: {p: [-3.0, 3.6739403974420594e-16, -10]}}
  - {mass: 2.2, autopilot: {mode: attitude}, drag: {quadratic: 0.06}, initial: {p: [-1.5000000000000013, -2.598076211353315, -10]}}
  - {mass: 2.2, autopilot: {mode: attitude}, drag: {quadratic: 0.06}, initial: {p: [1.5000000000000004, -2.598076211353316, -10]}}
load:
  kind: point
  mass: 4
  initial: {p: [0, 0, -7.354248688935409]}
cables:
  - {from: uav1, to: load, length: 4.0}
  - {from: uav2, to: load, length: 4.0}
  - {from: uav3, to: load, length: 4.0}
  - {from: uav4, to: load, length: 4.0}
  - {from: uav5, to: load, length: 4.0}
  - {from: uav6, to: load, length: 4.0}
wind:
  mean: [3, 0, 0]
controller:
  type: passivity
  design: 2
  period: 0.01
  graph: {type: ring}
  desired:
    - {p: [3.5, 0.0, 0]}
    - {p: [1.2500000000000002, 2.1650635094610964, 0]}
    - {p: [-1.7499999999999991, 3.0310889132455356, 0]}
    - {p: [-2.5, 3.061616997868383e-16, 0]}
    - {p: [-1.7500000000000016, -3.0310889132455343, 0]}
    - {p: [1.2500000000000002, -2.1650635094610964, 0]}
  gains: {kappa: [4, 4, 4], k: 4, Gamma: [0.1, 0.1, 0.1], Lambda: [2, 2, 2]}
  mission:
    accel_max: 0.3
    segments:
      - {t: 20, v: [1, 0, 0]}
log:
  rate_hz: 50
