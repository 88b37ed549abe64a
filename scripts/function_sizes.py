#!/usr/bin/env python3
"""Lists the longest C++ function bodies in the project (lines from the opening brace of a
function definition to its closing brace), longest first: the check behind the rule that no
function is over ~150 lines without a reason written at its top.

usage: scripts/function_sizes.py [--top N] [--over LINES] [DIR ...]   (default: pipeline api server cli)
A heuristic (no C++ parser): a definition is a line ending in `{` whose text before it looks like
a signature `name(...)` and is not a control statement, lambda or initialiser list."""
import argparse
import os
import re
import sys

CONTROL = re.compile(r'^\s*(if|for|while|switch|catch|do|else|try|return|namespace|struct|class|enum|union)\b')
SIGNATURE = re.compile(r'([A-Za-z_~][\w:<>~]*)\s*\([^;]*\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[\w:<>]+)?\s*(:\s*.*)?\{\s*$')


def strip(line):
    line = re.sub(r'//.*', '', line)
    return re.sub(r'"(\\.|[^"\\])*"', '""', line)


def functions(path):
    with open(path, encoding='utf-8', errors='replace') as f:
        lines = [strip(l) for l in f]
    out, i = [], 0
    while i < len(lines):
        text = lines[i]
        # A signature may span lines: join up to three previous lines that do not end a statement.
        sig = text
        for k in range(1, 4):
            if i - k < 0 or re.search(r'[;{}]\s*$', lines[i - k]):
                break
            sig = lines[i - k].rstrip('\n') + ' ' + sig
        m = SIGNATURE.search(sig)
        if m and not CONTROL.match(sig) and '[' not in sig.split('(')[0] and text.rstrip().endswith('{'):
            depth, j = 0, i
            while j < len(lines):
                depth += lines[j].count('{') - lines[j].count('}')
                if depth <= 0:
                    break
                j += 1
            out.append((j - i + 1, path, i + 1, m.group(1)))
            i = j + 1
            continue
        i += 1
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--top', type=int, default=15)
    ap.add_argument('--over', type=int, default=0)
    ap.add_argument('dirs', nargs='*', default=['pipeline', 'api', 'server', 'cli'])
    a = ap.parse_args()
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
    found = []
    for d in a.dirs:
        for base, _, files in os.walk(os.path.join(root, d)):
            for name in files:
                if name.endswith(('.cpp', '.h')):
                    found += functions(os.path.join(base, name))
    found.sort(reverse=True)
    rows = [f for f in found if f[0] > a.over][: a.top]
    for n, path, line, name in rows:
        print(f'{n:5d}  {os.path.relpath(path, root)}:{line}  {name}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
