# expect: phases[0].locked[0] = first: must be an integer
# expect: phases[1] = 3: must be a map
phases:
  - {name: a, locked: [first]}
  - 3
