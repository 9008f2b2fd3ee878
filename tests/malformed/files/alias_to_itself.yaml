# An alias inside the mapping it names: a cycle.
uav: {mass: 2.5}
load: {mass: 0.25, length: 4.2}
wind: &w {mean: [0, 0, 0], x: *w}
