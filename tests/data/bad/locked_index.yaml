# expect: phases[0].locked[0] = 3: must be a segment index in 1..2
# expect: phases[0].locked[1] = 0: must be a segment index in 1..2
# expect: phases[1].locked = [1, 1]: must not repeat a segment
phases:
  - {name: a, locked: [3, 0]}
  - {name: b, locked: [1, 1]}
