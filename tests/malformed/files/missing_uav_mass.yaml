uav: {inertia: [0.03, 0.03, 0.05]}
load: {mass: 0.25, length: 4.2}
