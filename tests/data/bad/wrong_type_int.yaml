# expect: plant.nodes = abc: must be an integer
plant:
  nodes: abc
