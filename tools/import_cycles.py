#!/usr/bin/env python3
"""Reports file-level import cycles in src/: an arrow a -> b where a.rs names
b through `crate::`, `super::` or `fewlines::` paths (use lines and inline
paths; `mod tests` blocks at the bottom of a file are left out). Exits 1 and
prints each cycle found, else prints "no cycles" and exits 0."""
import os, re, sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src")

def module_of(path):
    rel = os.path.relpath(path, ROOT)[:-3].split(os.sep)
    if rel[-1] in ("mod", "lib", "main"):
        rel = rel[:-1]
    return rel

files = {}
for d, _, names in os.walk(ROOT):
    for n in names:
        if n.endswith(".rs"):
            p = os.path.join(d, n)
            files[tuple(module_of(p))] = os.path.relpath(p, ROOT)

def resolve(parts):
    """The longest prefix of `parts` that names a file's module."""
    for k in range(len(parts), -1, -1):
        if tuple(parts[:k]) in files:
            return tuple(parts[:k])
    return None

PATH = re.compile(r"\b(crate|super|fewlines)((?:::\w+)+)")
GROUP = re.compile(r"\b(crate|super|fewlines)((?:::\w+)*)::\{([^;]*?)\}", re.S)

edges = {}
for mod, rel in files.items():
    text = open(os.path.join(ROOT, rel)).read()
    cut = re.search(r"^#\[cfg\(test\)\]\s*\nmod tests", text, re.M)
    if cut:
        text = text[: cut.start()]
    text = re.sub(r"//.*", "", text)
    is_dir_module = os.path.basename(rel) in ("mod.rs", "lib.rs", "main.rs")

    targets = set()
    def add(kind, rest):
        parts = [p for p in rest.split("::") if p]
        if kind == "super":
            start = list(mod[:-1])
        else:
            start = []
        while parts and parts[0] == "super":
            start = start[:-1]
            parts = parts[1:]
        t = resolve(start + parts)
        if t is not None and t != mod and t != ():
            targets.add(t)
    for m in GROUP.finditer(text):
        for item in re.split(r",", m.group(3)):
            item = item.strip().split(" as ")[0].strip()
            if item and item != "self":
                add(m.group(1), m.group(2) + "::" + item.split("::{")[0])
            elif item == "self":
                add(m.group(1), m.group(2))
    for m in PATH.finditer(text):
        add(m.group(1), m.group(2))
    # A directory module re-exporting its children is not an arrow back.
    edges[mod] = {t for t in targets if not (len(t) > len(mod) and t[: len(mod)] == mod and is_dir_module)}

def name(m):
    return files[m]

# Tarjan's strongly connected components.
index, low, stack, on, comps = {}, {}, [], set(), []
sys.setrecursionlimit(10000)
def visit(v):
    index[v] = low[v] = len(index)
    stack.append(v); on.add(v)
    for w in edges.get(v, ()):
        if w not in index:
            visit(w); low[v] = min(low[v], low[w])
        elif w in on:
            low[v] = min(low[v], index[w])
    if low[v] == index[v]:
        comp = []
        while True:
            w = stack.pop(); on.discard(w); comp.append(w)
            if w == v:
                break
        if len(comp) > 1:
            comps.append(comp)
for v in list(edges):
    if v not in index:
        visit(v)

if comps:
    for c in comps:
        members = set(c)
        print("cycle: " + ", ".join(sorted(name(m) for m in c)))
        for m in sorted(c):
            for t in sorted(edges[m] & members):
                print(f"  {name(m)} -> {name(t)}")
    sys.exit(1)
print("no cycles")
