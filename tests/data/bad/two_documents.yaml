# expect: yaml: a scenario file holds one document, found 2 (only the first is read)
name: first
---
name: second
