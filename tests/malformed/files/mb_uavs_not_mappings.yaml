model: multibody
uavs: [1, 2]
load: {mass: 0.5}
