# A duplicate key inside a list item (uavs[1]).
model: multibody
sim: {duration: 1, dt: 0.001}
uavs:
  - {mass: 2.5, initial: {p: [1.5, 0, -10]}}
  - mass: 2.5
    initial: {p: [-1.5, 0, -10]}
    mass: 2.6
load: {mass: 0.5, initial: {p: [0, 0, -8]}}
cables:
  - {from: uav1, to: load, length: 2.5}
  - {from: uav2, to: load, length: 2.5}
