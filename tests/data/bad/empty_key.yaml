# expect: "": unknown key (known keys: name, description, seed, plant, integrator, sensors, controller, phases, output, world, limits, loads, rig)
# expect: plant."": unknown key (known keys: kind, length, dimension, base, c_sign, gravity, theta, q, rho_b, g, area, segments, vertebrae, nodes, initial, chain, base_pose)
# Found by the fuzzer (scripts/fuzz.sh): an empty key was reported with an empty field name.
"": 1
plant: {"": 1}
