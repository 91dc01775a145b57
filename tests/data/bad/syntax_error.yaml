# expect: yaml: syntax error at line 4, column 9: illegal map value
plant:
  length: 1.0
   nodes: 96
