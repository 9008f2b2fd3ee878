name: /abs/dir
uav: {mass: 2.5}
load: {mass: 0.25, length: 4.2}
controller:
  trajectory: {waypoints: [{p: [1, 0, -10]}]}
