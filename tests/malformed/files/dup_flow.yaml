# A duplicate key in a flow mapping.
uav: {mass: 2.5}
load: {mass: 0.25, length: 4.2}
wind: {mean: [1, 0, 0], mean: [2, 0, 0]}
controller:
  trajectory: {waypoints: [{p: [1, 0, -10]}]}
