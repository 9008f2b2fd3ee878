# Design 2 with the default desired positions (the initial ones): two vehicles start on one point.
model: multibody
sim: {duration: 1, dt: 0.001}
uavs:
  - {mass: 2, autopilot: {mode: ideal}, initial: {p: [0, 0, -10]}}
  - {mass: 2, autopilot: {mode: ideal}, initial: {p: [0.1, 0, -10]}}
load: {mass: 1, initial: {p: [0.05, 0, -8]}}
cables:
  - {from: uav1, to: load, length: 2.5, slack: true}
  - {from: uav2, to: load, length: 2.5, slack: true}
controller: {type: passivity}
