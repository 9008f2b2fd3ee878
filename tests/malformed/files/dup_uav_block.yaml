# A second uav: block (yaml-cpp keeps both; the first used to win silently).
name: dup_uav_block
uav:
  mass: 2.5
load: {mass: 0.25, length: 4.2}
controller:
  trajectory: {waypoints: [{p: [1, 0, -10]}]}
uav:
  mass: 3.5
