# Design 2 transit (Section 7.5) as flown in the field trial of Section 7.7 (ch7_field_light:
# 3 x 2.2 kg on attitude autopilots, 1.0 kg load on 5 m ropes, gusty side wind, scripted 2 m/s
# mission, 30 Hz controller), each vehicle on its own sensor chain: RTK GNSS at 10 Hz arriving
# 200 ms late, 25 Hz telemetry, 100 Hz IMU, load cell; each link is the vehicle's own estimate
# against what the others broadcast. (With the ideal-force vehicles and Section 7.6 gains of
# ch7_design2, raw delayed RTK diverges; the field configuration is the one the thesis flew.)
# Navigation: fused, the Chapter 9 estimator (IMU + delayed RTK, roll-back and replay).
# Radio: instant.
name: ch7_design2_rtk_fused
description: "Ch. 7 Design 2 field transit on 10 Hz / 200 ms RTK, fused navigation"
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
  mass: 1.0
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
  profile: onboard
  gnss: {period: 0.1, latency: 0.2, sigma_p_fix: 0.02, sigma_v_rtk: 0.03}
  imu: {period: 0.01, accel_sigma: 0.05, gyro_sigma: 0.002}
  telemetry: {period: 0.04, latency: 0.02}
  load_cell: {sigma: 0.05}
  nav: {mode: fused}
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
