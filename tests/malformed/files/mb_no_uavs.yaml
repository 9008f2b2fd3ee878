model: multibody
sim: {duration: 1, dt: 0.001}
uavs: []
load: {mass: 0.5}
