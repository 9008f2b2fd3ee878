# Thesis Section 6.4: coordinated path following (Chapter 6). Three 4 kg multirotors carry a 1 kg
# load on 2 m wires along a circle of radius R = 10 m. Each follows its own path from the path
# generator (6.51)-(6.56) (mu = 60 deg, l = 0/120/-120 deg, the load frame tilted with the load
# acceleration) with the backstepping law (6.19)-(6.45), cancelling its measured load force, and
# synchronises its path parameter gamma with its neighbours by (6.50) over the complete graph.
# Speed profile (6.57)-(6.60): 0.5 -> 3 m/s over the first third of the circle, 3 m/s over the
# second, down to a stop over the last. K_p = K_d = 5 I, k_psi = 1, k_eta = 20, K1 = K2 = 30;
# tilt limit 30 deg; RK4 at 100 Hz. The vehicles start in formation about the load at gamma = 0
# but with path parameters 0.5 / 0 / -0.5 m, so coordination has work to do (Figure 6.5).
name: ch6_circle
description: "Ch. 6 coordinated path following: 3 x 4 kg carry 1 kg around a 10 m circle at up to 3 m/s"
model: multibody
sim:
  duration: 45
  dt: 0.01
  integrator: rk4
uavs:
  - mass: 4
    autopilot: {mode: attitude, bandwidth: 8, damping: 1.0, tilt_max_deg: 30}
    drag: {quadratic: 0}
    initial: {p: [9.9955860214494336, 1.0000000000000002, -11.732045183242445], att_deg: [0, 0, 90]}
  - mass: 4
    autopilot: {mode: attitude, bandwidth: 8, damping: 1.0, tilt_max_deg: 30}
    drag: {quadratic: 0}
    initial: {p: [9.1295634298282096, -0.49999999999999983, -11.729838193967161], att_deg: [0, 0, 90]}
  - mass: 4
    autopilot: {mode: attitude, bandwidth: 8, damping: 1.0, tilt_max_deg: 30}
    drag: {quadratic: 0}
    initial: {p: [10.861608613070656, -0.49999999999999994, -11.734252172517728], att_deg: [0, 0, 90]}
load:
  kind: point
  mass: 1
  drag: {quadratic: 0}
  initial: {p: [10, 0, -10]}
cables:
  - {from: uav1, to: load, length: 2.0}
  - {from: uav2, to: load, length: 2.0}
  - {from: uav3, to: load, length: 2.0}
sensors:
  period: 0.01
controller:
  type: path_following
  period: 0.01
  path: {type: circle, origin: [0, 0, -10], radius: 10, heading_deg: 0, turn: right}
  # accel_end = 2 pi R / 3, decel_start = 4 pi R / 3, stop = 2 pi R (m of load path)
  speed: {v0: 0.5, v_max: 3, v_end: 0, accel_end: 20.943951023931955, decel_start: 41.887902047863911, stop: 62.831853071795862}
  formation: {mu_deg: [60, 60, 60], l_deg: [0, 120, -120]}
  gamma0: [0.5, 0, -0.5]
  gains: {Kp: [5, 5, 5], Kd: [5, 5, 5], k_psi: 1, k_eta: 20, K1: 30, K2: 30}
  graph:
    type: adjacency
    adjacency: [[2, 3], [1, 3], [1, 2]]   # complete graph: every vehicle talks to the other two
log:
  rate_hz: 100
