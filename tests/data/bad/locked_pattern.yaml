# Three segments; locking only the middle one leaves a free segment on each side.
# expect: phases[1].locked = [2]: the locked segments must be the first ones (proximal, e.g. [1]), the last ones (distal, e.g. [3]) or all 3: the plant solves one free interval, which starts at the base or ends at the tip (spec §3.3)
plant: {segments: [0.25, 0.5, 1.0]}
phases:
  - {name: free, duration: 1}
  - {name: middle, duration: 1, locked: [2]}
  - {name: proximal, duration: 1, locked: [1, 2]}
  - {name: distal, duration: 1, locked: [3]}
