# expect: metrics[1] = final.tip_w: no column 'tip_w' in this scenario's run (timeseries.csv)
axes: [{path: controller.k1, values: [1, 2]}]
metrics: [status, final.tip_w]
