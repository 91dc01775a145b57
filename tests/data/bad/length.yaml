# expect: plant.length = -1: must be > 0
plant:
  length: -1
