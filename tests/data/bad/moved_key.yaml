# expect: output.cylinder_radius = 0.1: was removed: use world.cylinder.radius
# The coil's cylinder is world geometry, not an output option.
output: {cylinder_radius: 0.1}
