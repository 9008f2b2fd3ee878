# The kinematic controller needs cable k from uav k to the load.
model: multibody
sim: {duration: 1, dt: 0.01}
uavs:
  - {mass: 4, initial: {p: [0, 0, -2]}}
load: {mass: 0.5, initial: {p: [0, 0, 0]}}
controller: {type: kinematic, period: 0.01}
sensors: {period: 0.01}
