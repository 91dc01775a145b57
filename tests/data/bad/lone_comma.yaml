# expect: yaml: syntax error at line 4, column 1: unexpected token (it starts no value)
# A lone comma: Debian's yaml-cpp 0.7 loops forever in LoadAll on it, allocating ~100 MB/s (upstream
# issue 1040); the reader counts documents on the event parser and stops at a token that starts no value.
,
