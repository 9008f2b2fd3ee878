# Controller contract (tests/test_controller_contract.cpp): the Table 3.1 vehicle and load
# hovering at rest in still air; the contract test sets controller.type.
name: single_lift_hover
description: "Contract case: single lift hovering at rest, still air"
sim: {duration: 10, dt: 0.001}
uav:
  mass: 2.5
  autopilot: {mode: attitude, bandwidth: 12, damping: 0.9, tilt_max_deg: 35}
  drag: {quadratic: 0.06}
  initial: {p: [0, 0, -10]}
load: {mass: 0.25, length: 4.2, damping: 0.02}
controller: {period: 0.01}
log: {rate_hz: 50}
