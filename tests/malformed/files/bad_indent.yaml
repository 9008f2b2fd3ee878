uav:
  mass: 2.5
    inertia: [1, 1, 1]
