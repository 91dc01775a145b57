# expect: base = missing.yaml: cannot read the scenario file (a path relative to the sweep file's folder)
base: missing.yaml
axes: [{path: controller.k1, values: [1, 2]}]
