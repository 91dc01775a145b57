# expect: name = seq\xFF1: must be valid UTF-8 text
# expect: phases[0].name = \xC3(: must be valid UTF-8 text
# Invalid bytes in strings: they used to validate, simulate, then fail writing summary.json.
name: "seqÿ1"
phases:
  - {name: "Ã(", duration: 1.0}
