model: airship
uav: {mass: 2.5}
