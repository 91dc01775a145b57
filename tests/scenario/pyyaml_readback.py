"""Reads a resolved scenario with PyYAML (a YAML 1.1 reader) and checks every leaf against the values
the C++ spec holds, given as lines `path<TAB>type<TAB>value` (type float, int, bool, str; a list leaf
has one line per element, path ending in [i], plus a `path<TAB>list<TAB>n` line).

usage: pyyaml_readback.py resolved.yaml expected.tsv    (exit 0 when every value reads back equal)
"""
import re
import sys

import yaml


def walk(doc, path):
    node = doc
    for part in re.findall(r"[^.\[\]]+|\[\d+\]", path):
        node = node[int(part[1:-1])] if part.startswith("[") else node[part]
    return node


def main(resolved, expected):
    with open(resolved, encoding="utf-8") as f:
        doc = yaml.safe_load(f)
    problems = []
    count = 0
    with open(expected, encoding="utf-8") as f:
        for line in f:
            path, kind, text = line.rstrip("\n").split("\t", 2)
            count += 1
            try:
                got = walk(doc, path)
            except (KeyError, IndexError, TypeError) as e:
                problems.append(f"{path}: missing ({e!r})")
                continue
            if kind == "float":
                ok = type(got) is float and got == float(text)
            elif kind == "int":
                ok = type(got) is int and got == int(text)
            elif kind == "bool":
                ok = type(got) is bool and got == (text == "true")
            elif kind == "list":
                ok = type(got) is list and len(got) == int(text)
            else:
                ok = type(got) is str and got == text
            if not ok:
                problems.append(f"{path}: PyYAML reads {got!r} ({type(got).__name__}), expected {kind} {text}")
    for p in problems:
        print(p)
    print(f"{count} values, {len(problems)} differ")
    return 1 if problems or count == 0 else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
