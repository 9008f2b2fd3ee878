# Thesis Section 5.2.1: distributed kinematic control (Chapter 5). Three 4 kg multirotors hold a
# 0.5 kg load on 2 m ropes to their centres of gravity; each measures only the tension and the
# angles (mu, l) of its own wire and drives them to mu_d = 45 deg, l_d = -120/0/120 deg with
# (5.11) and the velocity controller (5.9)-(5.10) through Algorithm 5.1 (autopilot bandwidth
# 5 rad/s, tilt limit 15 deg); RK4 at 100 Hz. The load is free: it drifts (Figure 5.4b).
name: ch5_formation
description: "Ch. 5 kinematic control: 3 x 4 kg form mu = 45 deg, l = -120/0/120 deg from wire angles"
model: multibody
sim:
  duration: 30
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
log:
  rate_hz: 100
