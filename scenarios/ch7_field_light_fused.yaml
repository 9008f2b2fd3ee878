# Thesis Section 7.7 (field trial, Table 7.1) on the platform that flew it (issue 14 item 5):
# Design 2 on three hexacopters carrying a 1.0 kg load on 5 m ropes in a gusty 4-6 m/s side
# wind, each vehicle on its own sensor chain, talking to the others over the TDMA radio.
# Navigation fused: the Chapter 9 estimator (IMU + delayed RTK, roll-back and
# replay) -- the future work of thesis Ch. 9 L2939-2945, NOT what was flown.
#
# Where every value comes from ("thesis L123" = line 123 of the thesis text;
# "SEED-NOTES L123" = SEED-NOTES.md (the design notes), the notes on the thesis' own on-board
# DUNE implementation; "ASSUMPTION" = no number in either, value kept from the project's file):
# Vehicles
#   mass 2.2 kg ......................... thesis L33 (Ch. 2 summary: "hexacopter ... weighing 2.2 kg"),
#                                         L2724 (Sec. 8.4: "multirotors weigh approx. 2.2 kg")
#   autopilot mode attitude ............. thesis Sec. 2.3 L264 (Pixhawk + APM:Copter does the low-level
#                                         control), Sec. 8.4.2 L2744 (DUNE sends a desired acceleration,
#                                         the Pixhawk computes roll, pitch and thrust) = Algorithm 5.1
#   autopilot bandwidth 8 rad/s, damping 0.9 .. ArduCopter 3.3 (the fork flown, thesis L2740), its
#                                         default angle P of 4.5 1/s (STB_RLL_P/STB_PIT_P, config.h) on a faster
#                                         rate loop: the attitude lags a command by 1/4.5 = 0.22 s at low
#                                         frequency, as this model's 2 zeta / omega_n = 0.225 s does
#                                         (omega_n = 9 zeta for any rate-loop damping; 0.9 is ASSUMED)
#   tilt_max 30 deg ..................... ASSUMPTION (ArduCopter's ANGLE_MAX default is 45 deg)
#   inertia, thrust limits (defaults) ... ASSUMPTION
#   drag quadratic 0.06 (vehicle), 0.05 (load) .. ASSUMPTION
#   start positions: 5 m equilateral triangle .. thesis Sec. 7.7 L2458 (also the desired formation)
# Load and ropes
#   load 1.0 kg ........................ thesis Sec. 7.7 L2462-2464 ("~1 kg" light, "~2.2 kg" heavy)
#   rope 5 m, rigid ..................... ASSUMPTION (no rope length for Ch. 7 in the thesis)
# Wind (the day)
#   mean 5 m/s across the track ......... thesis Sec. 7.7 L2473 ("estimated 4-6 m/s from the right to
#                                         the left", Figure 7.13: across the formation); the direction
#                                         relative to north is an ASSUMPTION (east, 90 deg to the transit)
#   gusts +1.5 / -1.0 m/s, Dryden sigma 0.6/0.6/0.3 m/s, L 60/60/20 m .. ASSUMPTION (Sec. 7.7 says only
#                                         "heavy winds", L2473; 5 m/s +/- about 1 m/s spans its 4-6 m/s)
# Sensors (sensors.profile onboard: each controller sees only its own samples)
#   RTK GNSS 10 Hz (period 0.1 s) ....... thesis Sec. 8.4.2 L2746 ("position and velocity ... at 10 Hz",
#                                         u-blox M8T + RTKLIB, also Sec. 2.6 L340)
#   RTK latency 0.2 s ................... thesis Sec. 8.4.2 L2750 ("total delay of approx. 200 ms"),
#                                         Ch. 9 L2941 ("typically 100-200 ms")
#   RTK noise sigma_p_fix 0.02 m ........ thesis Sec. 2.6 L340 ("centimeter-level"); the 2 cm itself is an
#                                         ASSUMPTION; sigma_v_rtk 0.03 m/s ASSUMPTION
#   telemetry 25 Hz (0.04 s), 0.03 s late  thesis Sec. 8.4.2 L2744 ("25 Hz, with a measured maximum
#                                         latency of 30 ms"; the maximum is used)
#   IMU 100 Hz and its noise, load cell sigma .. ASSUMPTION (Design 2 does not read the load cell; the
#                                         IMU feeds the attitude the vehicle knows and, in the fused
#                                         files only, the Chapter 9 filter)
#   nav.mode fused ..................... thesis Ch. 9 L2939-2945 (future work, not flown)
#   nav.velocity navigation ............ the filter's own velocity (current, not 200 ms old)
# Radio (links.type radio)
#   TDMA, constant latency, no loss ..... thesis Sec. 2.7 L353 (Ubiquiti 5.8 GHz, TDMA: "constant
#                                         transfer-delay"), Sec. 8.4.2 L2752-2765 (Rocket M5, AIRMAX,
#                                         "minimal latency variance")
#   latency 0.02 s, slot 0.01 s (30 ms frame for 3 vehicles) .. ASSUMPTION (no number in the thesis;
#                                         the values of the bundled ch7_design2_outage.yaml)
# Controller (not platform; kept from today's file, none tuned here)
#   Design 2 ............................ thesis Sec. 7.7 L2458
#   30 Hz (period 0.033 s) .............. SEED-NOTES L107 (formation controller 30 Hz)
#   link gain kappa 0.65 ................ SEED-NOTES L137 ("link gain about 0.65")
#   k 4, Gamma 0.5, Lambda 1 ............ ASSUMPTION
#   theta_hat saturated at 8 N .......... thesis Sec. 7.7 L2473 (bias "set to a too low value"); SEED-NOTES
#                                         L136 ("the equivalent of a 10 m/s wind"); 8 N ASSUMPTION
#   mission: climb 1 m/s, north at 2 m/s, accel 0.5 m/s^2 .. ASSUMPTION (thesis L2458: the pilot set
#                                         velocities and accelerations by remote control; no numbers)
name: ch7_field_light_fused
description: "Ch. 7 field trial (Table 7.1) on the 2016 platform: 3 x 2.2 kg, 1.0 kg load, RTK 10 Hz / 200 ms, fused nav, TDMA radio, gusty side wind"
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
  telemetry: {period: 0.04, latency: 0.03}
  load_cell: {sigma: 0.05}
  nav: {mode: fused}
links: {type: radio, latency: 0.02, slot: 0.01}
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
