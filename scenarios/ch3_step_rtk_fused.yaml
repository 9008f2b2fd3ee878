# Issue: the on-board platform. The damped step of ch3_step_damped flown on the real sensor
# chain of Chapter 2: RTK GNSS at 10 Hz arriving 200 ms late (Section 8.4.6), 25 Hz attitude
# telemetry, a 100 Hz IMU, a noisy load cell. The velocity gains K2 are lowered from 6 to 2 and
# the wind-estimate gain rho from 2 to 0.5 (both files alike): with the ch3_step_damped gains, raw
# delayed RTK drives the loop unstable (the wire goes slack at 15.8 s).
# Navigation: fused: the Chapter 9 estimator (IMU + delayed RTK, roll-back and replay) gives current-time p, v.
name: ch3_step_rtk_fused
description: "Ch. 3 damped step on 10 Hz / 200 ms RTK, fused navigation"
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
  gains: {K1: [1, 1, 1], K2: [2, 2, 2, 1, 1], rho: 0.5}
  reference: {omega: 2.5, zeta: 1.5, v_max: 4, a_max: 7, j_max: 10}
  trajectory:
    type: waypoints
    waypoints:
      - {p: [20, 0, -10]}
  shaper: {enabled: true, zeta: 0.0}
  delayed_feedback: {enabled: true, gain: 0.325, delay_factor: 0.325}
  sigmoid: {enabled: true, k: 30, p_c: 0.7, a_threshold: 0.2, window: 2.0}
sensors:
  period: 0.01
  profile: onboard
  gnss: {period: 0.1, latency: 0.2, sigma_p_fix: 0.02, sigma_v_rtk: 0.03}
  imu: {period: 0.01, accel_sigma: 0.05, gyro_sigma: 0.002}
  telemetry: {period: 0.04, latency: 0.02}
  load_cell: {sigma: 0.05}
  nav: {mode: fused}
log:
  rate_hz: 200  # the raw case oscillates: finer samples for the log-only Newton check
