# Controller contract (tests/test_controller_contract.cpp): one multirotor with a point load
# hanging straight below it on a rigid cable, at rest in still air; its scripted force (for the
# open-loop controller) holds both. The contract test sets controller.type.
name: multibody_hover
description: "Contract case: one multirotor and its load hovering at rest, still air"
model: multibody
sim: {duration: 10, dt: 0.001}
uavs:
  - {mass: 2.5, autopilot: {mode: attitude, bandwidth: 12, damping: 0.9, tilt_max_deg: 35},
     drag: {quadratic: 0.06}, initial: {p: [0, 0, -10]}, force: [0, 0, -26.9775]}
load:
  kind: point
  mass: 0.25
  initial: {p: [0, 0, -6]}
cables:
  - {from: uav1, to: load, length: 4, kind: rigid}
controller: {period: 0.01}
log: {rate_hz: 50}
