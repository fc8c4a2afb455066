#!/usr/bin/python3
"""Checks that every repository path named in README.md and docs/*.md exists.

A path is named
  - in code spans (`firmware/motor/quadrature.c`) and bare text, when it starts with one
    of the repository's top-level directories or is a top-level file (README.md, ...);
    it is taken from the repository root;
  - as a Markdown link or image target ([text](figures/fig3.png)), taken from the
    document's own directory (external links, anchors and mail addresses are skipped).
Braces expand (`quadrature.{h,c}` names two files), `*` globs must match something,
a trailing `:line`, `#anchor` or punctuation is dropped. Paths inside the build tree
(build/...) and placeholders (`<name>`, `...`, `N`) are not checked.

Usage: check-doc-paths.py [REPO_ROOT]   (default: the parent of this script's directory)
Exit status 0 when every path exists, 1 with one line per broken path otherwise.
"""
import glob
import os
import re
import sys

TOP_FILES = {"README.md", "CMakeLists.txt", "CMakePresets.json", "LICENSE", ".clang-format", ".gitignore"}
SKIP_PREFIXES = ("build/", "/", "~")
# A run of path characters; braces for {a,b} alternatives, * for globs.
TOKEN = re.compile(r"[A-Za-z0-9_.\-/{},*+]+")
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


def expand_braces(p):
    m = re.search(r"\{([^{}]*)\}", p)
    if not m:
        return [p]
    out = []
    for alt in m.group(1).split(","):
        out.extend(expand_braces(p[: m.start()] + alt + p[m.end():]))
    return out


def top_dirs(root):
    return {d for d in os.listdir(root) if os.path.isdir(os.path.join(root, d)) and d not in (".git", "build")}


def candidate(token, dirs):
    t = token.strip(".,;:)")
    t = re.sub(r":\d+(-\d+)?$", "", t)
    if not t or t.startswith(SKIP_PREFIXES) or "..." in t or "<" in t:
        return None
    head = t.split("/", 1)[0]
    if "/" in t and head in dirs:
        return t
    if t in TOP_FILES:
        return t
    return None


def exists(root, rel):
    for p in expand_braces(rel):
        full = os.path.join(root, p)
        if any(c in p for c in "*?["):
            if not glob.glob(full):
                return False
        elif not os.path.exists(full.rstrip("/")):
            return False
    return True


def check_file(root, doc, dirs):
    broken = []
    base = os.path.dirname(doc)
    with open(os.path.join(root, doc), encoding="utf-8") as f:
        text = f.read()
    in_fence = False
    for n, line in enumerate(text.splitlines(), 1):
        if line.lstrip().startswith("```"):
            in_fence = not in_fence
        # Link targets, relative to the document.
        for m in LINK.finditer(line):
            target = m.group(1).split("#", 1)[0]
            if not target or re.match(r"^[a-z][a-z0-9+.-]*:", target):
                continue
            rel = os.path.normpath(os.path.join(base, target))
            if rel.startswith(SKIP_PREFIXES) or rel.startswith(".."):
                continue
            if not exists(root, rel):
                broken.append((doc, n, target))
        # Paths from the root, in code spans, code blocks and prose.
        scrubbed = LINK.sub(" ", line)
        for m in TOKEN.finditer(scrubbed):
            tok = m.group(0)
            # `build/native/bin/x` and command lines: a token right after "build/" is skipped
            # by SKIP_PREFIXES; a token glued to other characters (e.g. a URL) is not a path.
            before = scrubbed[m.start() - 1] if m.start() > 0 else " "
            if before not in " `'\"(|[=":
                continue
            rel = candidate(tok, dirs)
            if rel and not exists(root, rel):
                broken.append((doc, n, rel))
    return broken


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
    dirs = top_dirs(root)
    docs = ["README.md"] + sorted(os.path.relpath(p, root) for p in glob.glob(os.path.join(root, "docs", "*.md")))
    broken = []
    for doc in docs:
        if os.path.exists(os.path.join(root, doc)):
            broken.extend(check_file(root, doc, dirs))
    for doc, n, path in broken:
        print(f"{doc}:{n}: no such path: {path}")
    print(f"check-doc-paths: {len(docs)} documents, {len(broken)} broken paths")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
