# expect: yaml: syntax error at line 4, column 8: end of sequence flow not found
plant:
  segments: [0.5, 1.0
  nodes: 96
