# Thesis Sections 3.7-3.8: the 20 m step of ch3_step (Table 3.1, constant unknown wind) with
# the complete swing-damping structure of Figure 3.16: ZV input shaping (3.76)-(3.79), delayed
# feedback (3.80)-(3.82) with G_d = 0.325, tau_d = 0.325 T_d (3.81), blended by the sigmoid
# schedule (3.83)-(3.85), k = 30, p_c = 0.7.
name: ch3_step_damped
description: "Ch. 3 single lift: the 20 m step with input shaping + delayed feedback + sigmoid schedule"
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
  shaper: {enabled: true, zeta: 0.0}
  delayed_feedback: {enabled: true, gain: 0.325, delay_factor: 0.325}
  sigmoid: {enabled: true, k: 30, p_c: 0.7, a_threshold: 0.2, window: 2.0}
log:
  rate_hz: 100
