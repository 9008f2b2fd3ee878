# model: recovery has one uav: (two identical multirotors), not uavs:.
model: recovery
sim: {duration: 45, dt: 0.002}
uavs: [{mass: 2.2}]
