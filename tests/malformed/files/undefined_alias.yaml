uav: *nope
