# expect: yaml: the document must be a map of sections (plant, controller, phases, ...)
- plant
- controller
