# expect: invalid YAML
simulation:
	dt: 0.001
