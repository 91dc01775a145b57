# expect: output.sample_every = 0: records 10000002 rows of timeseries.csv, above limits.max_rows = 2000000 (raise output.sample_every or the limit)
# expect: output.snapshot_every = 0.01: records 97000097 rows of shapes.csv, above limits.max_snapshot_rows = 2000000
phases:
  - {name: long, duration: 10000.0}
output: {sample_every: 0, snapshot_every: 0.01}
