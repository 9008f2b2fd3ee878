uav: {mass: 2.5}
load: {mass: 0.25, length: 4.2}
load: {mass: 0.5, length: 4.2}
