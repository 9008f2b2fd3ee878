# a list, not a mapping
- uav
- load
