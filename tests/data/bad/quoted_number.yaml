# expect: plant.length = "1.5": must be a number (a quoted value is a string)
# expect: plant.nodes = "96": must be an integer (a quoted value is a string)
# expect: controller.k1 = "20": must be a number (a quoted value is a string)
# expect: sensors.tip_curvature.enabled = "true": must be true or false (a quoted value is a string)
# A quoted scalar is a string in YAML, whatever its text. Quoted enum names are fine (gravity below).
plant: {length: "1.5", nodes: '96', gravity: "off"}
controller: {k1: "20"}
sensors: {tip_curvature: {enabled: "true"}}
