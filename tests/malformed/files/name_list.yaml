name: [a, b]
uav: {mass: 2.5}
load: {mass: 0.25, length: 4.2}
