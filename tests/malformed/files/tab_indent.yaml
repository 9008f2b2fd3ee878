sim:
	dt: 0.001
