# A second sim: block.
sim: {duration: 10, dt: 0.001}
uav: {mass: 2.5}
load: {mass: 0.25, length: 4.2}
controller:
  trajectory: {waypoints: [{p: [1, 0, -10]}]}
sim: {duration: 20}
