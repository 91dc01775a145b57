# expect: plant.nodes: duplicate key (only the first value is read)
plant:
  nodes: 96
  nodes: 48
