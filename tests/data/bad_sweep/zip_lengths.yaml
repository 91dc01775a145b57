# expect: axes[1] = 3 values: combine: zip needs axes of one length (axes[0] has 2)
combine: zip
axes:
  - {path: controller.k1, values: [1, 2]}
  - {path: controller.k2, values: [1, 2, 3]}
