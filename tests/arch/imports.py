#!/usr/bin/env python3
"""The import graph of src/: every `use crate::…`/`super::…` edge between source files.

Checks that it has no cycle, that nothing in src/model names the HTTP layer, serde_json or
axum, and that the layers only import downwards:
main → config → server → http → export → catalogue → model.
Prints the layers' edge counts and exits non-zero on any violation.

    python3 tests/arch/imports.py [SRC]
"""
import re
import sys
from pathlib import Path

SRC = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parents[2] / "src")
LAYERS = ["main", "config", "server", "http", "export", "catalogue", "model"]


def module_of(path: Path) -> list[str]:
    """The module path of a file: src/http/endpoints/sumo.rs → [http, endpoints, sumo]."""
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "mod":
        parts.pop()
    if parts == ["lib"]:
        return []
    return parts


def strip_tests(text: str) -> str:
    """Drops comments (doc tests are the crate's users, not its modules) and the unit tests
    (`#[cfg(test)] mod tests { … }` at the end of a file), which may use fixtures above."""
    m = re.search(r"#\[cfg\(test\)\]\s*mod tests", text)
    text = text[: m.start()] if m else text
    return "\n".join(line for line in text.splitlines() if not line.lstrip().startswith("//"))


def file_of(module: list[str], files: dict) -> tuple | None:
    """The longest prefix of `module` that is a file (an item path ends in a file)."""
    for n in range(len(module), -1, -1):
        if tuple(module[:n]) in files:
            return tuple(module[:n])
    return None


def main() -> int:
    files = {tuple(module_of(p)): p for p in SRC.rglob("*.rs")}
    files.pop(tuple(["main"]), None)
    main_file = SRC / "main.rs"
    edges: dict[tuple, set] = {m: set() for m in files}
    problems = []
    for mod, path in list(files.items()) + [(("main",), main_file)]:
        text = strip_tests(path.read_text())
        edges.setdefault(mod, set())
        # `use` trees and inline paths: crate::a::b, super::a, accel_profiles::a (from main).
        for m in re.finditer(r"\b(crate|super|accel_profiles)((?:::\w+)+)", text):
            root, rest = m.group(1), m.group(2).split("::")[1:]
            # super:: names the parent of this file's module (for a mod.rs too).
            target = list(mod[:-1]) + rest if root == "super" else rest
            t = file_of(target, files)
            if t is not None and t != mod and t != ():
                edges[mod].add(t)
        if mod and mod[0] == "model":
            for bad in ("crate::http", "serde_json", "axum"):
                if bad in text:
                    problems.append(f"{path}: src/model must not use {bad}")
    # Layer order: an edge may only go to the same or a lower layer.
    for a, targets in edges.items():
        for b in targets:
            la = LAYERS.index(a[0]) if a and a[0] in LAYERS else None
            lb = LAYERS.index(b[0]) if b and b[0] in LAYERS else None
            if la is not None and lb is not None and lb < la:
                problems.append(f"upward import: {'/'.join(a)} → {'/'.join(b)}")
    # Cycles, by depth-first search over files.
    state: dict[tuple, int] = {}
    stack: list[tuple] = []

    def visit(n: tuple) -> None:
        state[n] = 1
        stack.append(n)
        for m in sorted(edges.get(n, ())):
            if state.get(m) == 1:
                cycle = stack[stack.index(m):] + [m]
                problems.append("cycle: " + " → ".join("/".join(c) for c in cycle))
            elif m not in state:
                visit(m)
        stack.pop()
        state[n] = 2

    for n in sorted(edges):
        if n not in state:
            visit(n)
    count = sum(len(t) for t in edges.values())
    print(f"import graph of {SRC}: {len(edges)} files, {count} edges")
    for p in problems:
        print("FAIL", p)
    print(f"imports: {0 if problems else 1} passed, {len(problems)} failed")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
