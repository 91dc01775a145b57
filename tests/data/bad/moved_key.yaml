# expect: output.cylinder_radius: this key moved: use world.cylinder.radius (world: {cylinder: {radius: 0.1}})
# The coil's cylinder is world geometry, not an output option.
output: {cylinder_radius: 0.1}
