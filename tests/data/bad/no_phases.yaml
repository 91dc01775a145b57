# expect: phases = []: must list at least one phase
phases: []
