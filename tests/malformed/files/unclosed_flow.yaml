sim: {duration: 2, dt: 0.001
uav: {mass: 2.5}
