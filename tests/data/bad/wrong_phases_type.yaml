# expect: phases = {name: x}: must be a list of phase maps
phases: {name: x}
