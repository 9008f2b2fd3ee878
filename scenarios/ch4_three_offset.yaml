# Thesis Section 4.4.3: three multirotors and a suspended point load on the Udwadia-Kalaba
# engine. Each cable is attached 0.1 m below its multirotor's centre of gravity, so the load
# induces a torque; each multirotor is commanded a force that cancels its measured constraint
# (cable) force and its weight, so only the attitudes move: each pitches/rolls until its cable
# passes through its centre of gravity (Figure 4.4).
name: ch4_three_offset
description: "Ch. 4 multibody: 3 multirotors, offset attachments, forces cancel the constraint forces"
model: multibody
sim:
  duration: 20
  dt: 0.001
  integrator: rk4
stabilization: {enabled: true, alpha: 20, beta: 20}
uavs:
  - mass: 2.5
    autopilot: {mode: ideal}
    angular_damping: 0.1
    drag: {quadratic: 0}
    initial: {p: [1.5, 0, -10]}
  - mass: 2.5
    autopilot: {mode: ideal}
    angular_damping: 0.1
    drag: {quadratic: 0}
    initial: {p: [-0.75, 1.299038105676658, -10]}
  - mass: 2.5
    autopilot: {mode: ideal}
    angular_damping: 0.1
    drag: {quadratic: 0}
    initial: {p: [-0.75, -1.299038105676658, -10]}
load:
  kind: point
  mass: 0.5
  initial: {p: [0, 0, -8.577124344467705]}
cables:
  - {from: uav1, to: load, from_point: [0, 0, 0.1], length: 2.0}
  - {from: uav2, to: load, from_point: [0, 0, 0.1], length: 2.0}
  - {from: uav3, to: load, from_point: [0, 0, 0.1], length: 2.0}
controller:
  type: cancel_constraint
  period: 0.01
log:
  rate_hz: 100
