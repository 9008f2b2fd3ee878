# Thesis Section 5.2.3: as ch5_formation, then, from t = 15 s (the formation has settled; a
# shared plan), each vehicle adds K_l (eta_ld - eta_l), K_l = 1, limited to 0.5 m/s and
# 0.25 m/s^2, to carry the load to [1, 5, 0] (the load position estimated from its own position
# and its measured wire).
name: ch5_transport
description: "Ch. 5 kinematic control: form up, then carry the load to [1, 5, 0] with K_l = 1"
model: multibody
sim:
  duration: 40
  dt: 0.01
  integrator: rk4
uavs:
  - mass: 4
    autopilot: {mode: attitude, bandwidth: 5, damping: 1.0, tilt_max_deg: 15}
    drag: {quadratic: 0}
    initial: {p: [-1.7320508075688774, -2.1211504774498138e-16, -0.9999999999999999]}   # mu = 30 deg, l = -180 deg, d = 2 m
  - mass: 4
    autopilot: {mode: attitude, bandwidth: 5, damping: 1.0, tilt_max_deg: 15}
    drag: {quadratic: 0}
    initial: {p: [0.7071067811865477, -1.2247448713915892, -1.414213562373095]}   # mu = 45 deg, l = -60 deg, d = 2 m
  - mass: 4
    autopilot: {mode: attitude, bandwidth: 5, damping: 1.0, tilt_max_deg: 15}
    drag: {quadratic: 0}
    initial: {p: [0.5000000000000002, 0.8660254037844388, -1.7320508075688772]}   # mu = 60 deg, l = 60 deg, d = 2 m
load:
  kind: point
  mass: 0.5
  drag: {quadratic: 0}
  initial: {p: [0, 0, 0]}
cables:
  - {from: uav1, to: load, length: 2.0}
  - {from: uav2, to: load, length: 2.0}
  - {from: uav3, to: load, length: 2.0}
sensors:
  period: 0.01
controller:
  type: kinematic
  period: 0.01
  k1: 1
  k2: 1
  Kp: [8, 8, 8]
  Kd: [2, 2, 2]
  v_max: 2
  mu_d_deg: [45, 45, 45]
  l_d_deg: [-120, 0, 120]
  transport: {enabled: true, target: [1, 5, 0], K_l: 1, start: 15, speed_max: 0.5, accel_max: 0.25}
log:
  rate_hz: 100
