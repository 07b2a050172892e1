#!/usr/bin/env python3
"""The import graph of the workspace: every edge between source files of the two crates.

An edge is a path a file names (`use` trees, braces and all, and inline `crate::…`,
`super::…`, `accel_model::…` paths), resolved to the file that defines the item: a `pub use`
is followed to where its item lives, so a re-export hides no edge. Checks that the graph
has no cycle, that the physics crate (crates/accel-model) names no HTTP, async or JSON crate,
and that the service's layers only import downwards:
main → config → server → http → table → export → catalogue → accel_model.
Prints the edge counts and exits non-zero on any violation.

    python3 tests/arch/imports.py [ROOT]      # the workspace at ROOT (default: this one)
    python3 tests/arch/imports.py --self-test # fails on planted cycles, one behind a re-export
"""
import re
import sys
import tempfile
from pathlib import Path

# (crate name as code names it, its source directory relative to the workspace root)
CRATES = [("accel_model", "crates/accel-model/src"), ("accel_profiles", "src")]
LAYERS = ["main", "config", "server", "http", "table", "export", "catalogue"]
FORBIDDEN_IN_MODEL = ("axum", "hyper", "tokio", "tower", "serde_json", "accel_profiles")


def strip(text: str) -> str:
    """Drops comments (doc tests are the crate's users, not its modules) and the unit tests
    (`#[cfg(test)] mod tests { … }` at the end of a file), which may use fixtures above."""
    m = re.search(r"#\[cfg\(test\)\]\s*mod tests", text)
    text = text[: m.start()] if m else text
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return "\n".join(re.sub(r"//.*", "", line) for line in text.splitlines())


def expand(tree: str) -> list[list[str]]:
    """The paths of a use tree: `a::{b, c::{d, e as f}}` → [a,b], [a,c,d], [a,c,e]."""
    tree = re.sub(r"\s+", "", tree)
    out: list[list[str]] = []

    def walk(prefix: list[str], s: str) -> None:
        depth, start, parts = 0, 0, []
        for i, ch in enumerate(s):  # split at top-level commas
            depth += ch == "{"
            depth -= ch == "}"
            if ch == "," and depth == 0:
                parts.append(s[start:i])
                start = i + 1
        parts.append(s[start:])
        for part in filter(None, parts):
            if "{" in part:
                head, inner = part.split("{", 1)
                walk(prefix + [p for p in head.split("::") if p], inner[: inner.rindex("}")])
            else:
                path = [p for p in re.sub(r"as\w+$", "", part).split("::") if p]
                out.append(prefix + [p for p in path if p != "self"] if path != ["self"] else prefix)

    walk([], tree)
    return out


class Crate:
    """One crate's files: module path → file, and each file's `pub use` aliases."""

    def __init__(self, name: str, src: Path):
        self.name, self.src = name, src
        self.files: dict[tuple, Path] = {}
        for p in src.rglob("*.rs"):
            parts = list(p.relative_to(src).with_suffix("").parts)
            if parts[-1] == "mod":
                parts.pop()
            if parts in (["lib"], ["main"]) and name == "accel_profiles":
                parts = [] if parts == ["lib"] else ["main"]
            elif parts == ["lib"]:
                parts = []
            self.files[tuple(parts)] = p
        self.text = {m: strip(p.read_text()) for m, p in self.files.items()}
        # (module, name) → the absolute path it re-exports.
        self.aliases: dict[tuple, list[str]] = {}
        for mod, text in self.text.items():
            for m in re.finditer(r"\bpub(?:\([^)]*\))?\s+use\s+([^;]+);", text):
                for path in expand(m.group(1)):
                    target = self.absolute(mod, path)
                    if target is not None:
                        self.aliases[(mod, path[-1])] = target

    def absolute(self, mod: tuple, path: list[str]) -> list[str] | None:
        """`path` as named in `mod`, from this crate's root (None for other crates)."""
        if not path:
            return None
        head, rest = path[0], path[1:]
        if head == "crate":
            return rest
        if head == "super" or head == "self":
            base = list(mod)
            while path and path[0] in ("super", "self"):
                if path[0] == "super":
                    base = base[:-1]
                path = path[1:]
            return base + path
        if tuple(list(mod) + [head]) in self.files:  # a child module named directly
            return list(mod) + path
        return None

    def resolve(self, path: list[str], seen: int = 0) -> tuple | None:
        """The file that defines the item at `path` (from the root), re-exports followed."""
        for n in range(len(path), -1, -1):
            mod = tuple(path[:n])
            if mod in self.files:
                rest = path[n:]
                alias = self.aliases.get((mod, rest[0])) if rest else None
                if alias is not None and seen < 20:
                    return self.resolve(alias + rest[1:], seen + 1)
                return mod
        return None


def graph(root: Path) -> tuple[dict, list[str]]:
    crates = {name: Crate(name, root / src) for name, src in CRATES if (root / src).is_dir()}
    edges: dict[tuple, set] = {}
    problems: list[str] = []
    for crate in crates.values():
        for mod, text in crate.text.items():
            node = (crate.name, mod)
            edges.setdefault(node, set())
            paths = []
            # A `pub use` is an alias, followed where it is named, not an edge of its own.
            for m in re.finditer(r"(\bpub(?:\([^)]*\))?\s+)?\buse\s+([^;]+);", text):
                if not m.group(1):
                    paths += expand(m.group(2))
            body = re.sub(r"\buse\s+[^;]+;", "", text)
            paths += [
                m.group(0).split("::")
                for m in re.finditer(r"\b(?:crate|super|self|accel_model|accel_profiles)(?:::\w+)+", body)
            ]
            for path in paths:
                if path and path[0] in crates and path[0] != crate.name:
                    other = crates[path[0]]
                    target = other.resolve(path[1:])
                    if target is not None:
                        edges[node].add((other.name, target))
                    continue
                absolute = crate.absolute(mod, path)
                if absolute is None:
                    continue
                target = crate.resolve(absolute)
                if target is not None and target != mod and target != ():
                    edges[node].add((crate.name, target))
            if crate.name == "accel_model":
                for bad in FORBIDDEN_IN_MODEL:
                    if re.search(rf"\b{bad}::", text):
                        problems.append(f"{crate.files[mod]}: the physics crate must not use {bad}")
    # Layer order in the service: an edge may only go to the same or a lower layer.
    def layer(node: tuple) -> int | None:
        name, mod = node
        if name == "accel_model":
            return len(LAYERS)
        return LAYERS.index(mod[0]) if mod and mod[0] in LAYERS else None

    for a, targets in edges.items():
        for b in targets:
            la, lb = layer(a), layer(b)
            if la is not None and lb is not None and lb < la:
                problems.append(f"upward import: {show(a)} → {show(b)}")
    # Cycles, by depth-first search over files.
    state: dict[tuple, int] = {}
    stack: list[tuple] = []

    def visit(n: tuple) -> None:
        state[n] = 1
        stack.append(n)
        for m in sorted(edges.get(n, ())):
            if state.get(m) == 1:
                cycle = stack[stack.index(m):] + [m]
                problems.append("cycle: " + " → ".join(show(c) for c in cycle))
            elif m not in state:
                visit(m)
        stack.pop()
        state[n] = 2

    for n in sorted(edges):
        if n not in state:
            visit(n)
    return edges, problems


def show(node: tuple) -> str:
    return node[0] + ":" + ("/".join(node[1]) or "lib")


def check(root: Path) -> int:
    edges, problems = graph(root)
    count = sum(len(t) for t in edges.values())
    print(f"import graph of {root}: {len(edges)} files, {count} edges")
    for p in problems:
        print("FAIL", p)
    print(f"imports: {0 if problems else 1} passed, {len(problems)} failed")
    return 1 if problems else 0


PLANTED = {
    # A cycle only a followed re-export shows: a → b (its re-export of b/inner's item) → a.
    "reexport": {
        "src/lib.rs": "pub mod a;\npub mod b;\n",
        "src/a.rs": "use crate::b::Item;\npub struct A;\n",
        "src/b/mod.rs": "mod inner;\npub use inner::Item;\n",
        "src/b/inner.rs": "use crate::{a::A, b};\npub struct Item;\n",
    },
    # The shape the physics had: equilibrium → extended (re-export) → traction → equilibrium.
    "grouped": {
        "crates/accel-model/src/lib.rs": "pub mod dynamics;\n",
        "crates/accel-model/src/dynamics/mod.rs": "pub mod equilibrium;\npub mod extended;\n",
        "crates/accel-model/src/dynamics/equilibrium.rs": "pub struct CannotClimb;\nfn f() { super::extended::speed(); }\n",
        "crates/accel-model/src/dynamics/extended/mod.rs": "pub mod traction;\npub use traction::{speed, Other};\n",
        "crates/accel-model/src/dynamics/extended/traction.rs": "use crate::dynamics::{equilibrium::CannotClimb, extended};\npub fn speed() {}\npub struct Other;\n",
    },
}
CLEAN = {
    "src/lib.rs": "pub mod a;\npub mod b;\n",
    "src/a.rs": "use crate::b::Item;\n",
    "src/b/mod.rs": "mod inner;\npub use inner::Item;\n",
    "src/b/inner.rs": "pub struct Item;\n",
}


def self_test() -> int:
    failed = 0
    for name, tree in list(PLANTED.items()) + [("clean", CLEAN)]:
        with tempfile.TemporaryDirectory() as d:
            for rel, text in tree.items():
                (Path(d) / rel).parent.mkdir(parents=True, exist_ok=True)
                (Path(d) / rel).write_text(text)
            _, problems = graph(Path(d))
            cycles = [p for p in problems if p.startswith("cycle")]
            ok = bool(cycles) if name != "clean" else not problems
            print(("ok  " if ok else "FAIL"), name, cycles or problems or "no problem")
            failed += not ok
    print(f"imports self-test: {3 - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    if sys.argv[1:] == ["--self-test"]:
        sys.exit(self_test())
    sys.exit(check(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[2]))
