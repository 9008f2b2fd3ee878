uav: {mass: 2.5}
load: {mass: 0.25}
controller:
  trajectory: {waypoints: [{p: [1, 0, -10]}]}
