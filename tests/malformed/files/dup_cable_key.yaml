# A duplicate key in a cable.
model: multibody
sim: {duration: 1, dt: 0.001}
uavs:
  - {mass: 2.5, initial: {p: [0, 0, -10]}}
load: {mass: 0.5, initial: {p: [0, 0, -7.5]}}
cables:
  - {from: uav1, to: load, length: 2.5, length: 3}
