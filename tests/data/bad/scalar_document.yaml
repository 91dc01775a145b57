# expect: yaml: the document must be a map of sections (plant, controller, phases, ...)
# A scalar document: one message, no spurious one about phases.
42
