? [uav, load]
: 3
