#!/usr/bin/env python3
"""The crate's module import graph, from the `crate::` / `super::` paths in
the code of src/ (comments and strings stripped), and its cycles.

Usage: python3 scripts/import_graph.py [--files] [--dot]

Nodes are top-level modules (`model`, `eval`, `constraints`, ...; names
re-exported at the crate root, such as `crate::Model`, resolve to the module
that defines them through lib.rs's `pub use` lines). With `--files`, nodes are
source files and a path resolves to the file of its longest module prefix
(a re-export in a mod.rs therefore counts as an import of that mod.rs).
A parent's `mod child;` is not an import, nor is anything a `#[cfg(test)]`
module uses. Exit status 1 if a cycle joins two top-level modules (with
`--files`, cycles inside one directory are listed but do not count).
"""
import os
import re
import sys

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src")


def strip(text):
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            i = n if j < 0 else j + 2
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append('""')
            i = j + 1
        elif c == "r" and re.match(r'r#*"', text[i:i + 5]) and not text[i - 1].isalnum():
            m = re.match(r'r(#*)"', text[i:])
            end = '"' + m.group(1)
            j = text.find(end, i + len(m.group(0)))
            out.append('""')
            i = n if j < 0 else j + len(end)
        elif c == "'" and re.match(r"'(\\.|[^\\'])'", text[i:i + 4]):
            m = re.match(r"'(\\.|[^\\'])'", text[i:])
            i += len(m.group(0))
        else:
            out.append(c)
            i += 1
    return "".join(out)


def drop_test_modules(code):
    """Removes `#[cfg(test)] mod name { ... }` blocks: unit tests may use
    anything in the crate (the built-in models, say) without being part of
    the library's import structure."""
    out, i = [], 0
    for m in re.finditer(r"#\[cfg\(test\)\]\s*mod\s+\w+\s*\{", code):
        if m.start() < i:
            continue
        out.append(code[i:m.start()])
        depth, j = 1, m.end()
        while j < len(code) and depth:
            depth += {"{": 1, "}": -1}.get(code[j], 0)
            j += 1
        i = j
    out.append(code[i:])
    return "".join(out)


def module_files():
    """Module path (tuple) -> file, for every .rs file under src/."""
    mods = {}
    for root, _, files in os.walk(SRC):
        for f in files:
            if not f.endswith(".rs"):
                continue
            rel = os.path.relpath(os.path.join(root, f), SRC)
            parts = rel[:-3].split(os.sep)
            if parts[-1] in ("mod", "lib"):
                parts = parts[:-1]
            mods[tuple(parts)] = rel
    return mods


def expand(tree):
    """Expand a use tree `a::{b, c::{d, e}}` into paths."""
    tree = re.sub(r"\s+", "", tree)
    depth, start, items = 0, 0, []
    brace = tree.find("{")
    if brace < 0:
        return [tree.split(" as ")[0]]
    prefix, body = tree[:brace], tree[brace + 1:tree.rfind("}")]
    for i, c in enumerate(body):
        if c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
        elif c == "," and depth == 0:
            items.append(body[start:i])
            start = i + 1
    items.append(body[start:])
    return [p for it in items if it for p in expand(prefix + it)]


def paths_of(code, here, mods):
    """Absolute module paths referenced in `code` of module `here`."""
    found = []
    for m in re.finditer(r"\buse\s+([^;]+);", code):
        for p in expand(m.group(1)):
            # `use child::Item` in a parent module: relative to `here`.
            first = p.split("::")[0]
            if tuple(here) + (first,) in mods:
                p = "::".join(["crate"] + list(here) + [p])
            found.append(p)
    # Inline paths (`crate::a::b`, `super::x`) outside use statements.
    body = re.sub(r"\buse\s+[^;]+;", "", code)
    found += re.findall(r"\b(?:crate|super)(?:::\w+)+", body)
    out = []
    for p in found:
        seg = [s for s in p.split("::") if s]
        if not seg:
            continue
        if seg[0] == "crate":
            out.append(tuple(seg[1:]))
        elif seg[0] in ("super", "self"):
            base = list(here)
            while seg and seg[0] in ("super", "self"):
                if seg.pop(0) == "super":
                    base = base[:-1]
            out.append(tuple(base + seg))
    return out


def main():
    by_file = "--files" in sys.argv
    mods = module_files()
    lib = strip(open(os.path.join(SRC, "lib.rs")).read())
    # Root re-exports: name -> top-level module.
    root = {}
    for m in re.finditer(r"\bpub\s+use\s+([^;]+);", lib):
        for p in expand(m.group(1)):
            seg = p.split("::")
            root[seg[-1]] = seg[0]
    edges = {}
    for here, rel in mods.items():
        code = drop_test_modules(strip(open(os.path.join(SRC, rel)).read()))
        src_node = rel if by_file else (here[0] if here else "lib")
        for path in paths_of(code, here, mods):
            if not path:
                continue
            if path[0] not in {m[0] for m in mods if m}:
                if path[0] in root:
                    path = (root[path[0]],) + path[1:]
                else:
                    continue
            if by_file:
                k = len(path)
                while k > 0 and path[:k] not in mods:
                    k -= 1
                dst = mods[path[:k]] if k else "lib.rs"
            else:
                dst = path[0]
            if dst != src_node and src_node not in ("lib", "lib.rs"):
                edges.setdefault(src_node, set()).add(dst)
    if "--dot" in sys.argv:
        print("digraph imports {")
        for a in sorted(edges):
            for b in sorted(edges[a]):
                print(f'  "{a}" -> "{b}";')
        print("}")
    else:
        for a in sorted(edges):
            print(f"{a} -> {', '.join(sorted(edges[a]))}")
    # Tarjan's strongly connected components.
    index, low, stack, on, sccs, counter = {}, {}, [], set(), [], [0]
    nodes = set(edges) | {b for v in edges.values() for b in v}

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                sccs.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(nodes):
        if v not in index:
            visit(v)
    out = sys.stderr if "--dot" in sys.argv else sys.stdout
    # Within one directory, a mod.rs that re-exports its children's items
    # while they use its types is Rust's facade pattern, not a corridor
    # between modules: reported, not counted.
    crossing = 0
    for c in sccs:
        tops = {n.split("/")[0].removesuffix(".rs") for n in c}
        kind = "cycle" if len(tops) > 1 else f"within {tops.pop()}/ (facade)"
        crossing += len(tops) > 1
        print(f"{kind} ({len(c)} nodes): {' '.join(c)}", file=out)
    if crossing:
        sys.exit(1)
    print("no cycles between top-level modules", file=out)


if __name__ == "__main__":
    main()
