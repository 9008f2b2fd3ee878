# A recovery scenario with the net's width given twice.
model: recovery
sim: {duration: 45, dt: 0.002}
uav: {mass: 2.2, thrust_max: 50}
net: {width: 5, height: 3, width: 6}
