# A duplicate key three levels down (controller.trajectory.waypoints[0]).
uav: {mass: 2.5}
load: {mass: 0.25, length: 4.2}
controller:
  trajectory:
    waypoints:
      - p: [1, 0, -10]
        hold: 1
        hold: 2
