uav: {mass: 2.5}
"": 1
