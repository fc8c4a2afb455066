#!/usr/bin/env python3
"""Checks a soft-core firmware image after it is linked.

1. Prints the image's size per memory: IMEM (code, constants, .data's load image) and
   DMEM (.data, .bss, reserved stack), against the regions of its linker script.
2. Fails when the image contains any floating-point routine (the soft core has no FPU,
   so float arithmetic would link soft-float helpers such as __addsf3 or __muldf3).
3. Computes the worst-case stack depth from main over the call graph that GCC wrote
   with -fcallgraph-info=su (one .ci file per object), and fails when it exceeds the
   stack the linker script reserves (__stack_size), or when the depth is unbounded
   (recursion, dynamic stack, calls through pointers). Library routines compiled
   without call-graph information (memcpy, __divdi3, ...) are leaves that are charged
   --library-frame bytes each.

Writes the report to --report and prints it.
"""
import argparse
import os
import re
import subprocess
import sys

FLOAT_HELPER = re.compile(
    r"^__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord|pow[i]?)[sdtx]f[23]$"
    r"|^__(float|floatun)[sdt]i[sdtx]f$"
    r"|^__fix(uns)?[sdtx]f[sdt]i$"
    r"|^__(extend|trunc)[sdtx]f[sdtx]f2$"
    r"|^(sqrt|sin|cos|tan|atan2?|exp|log|pow|fabs|floor|ceil|fmod|round)f?$")

NODE = re.compile(r'node:\s*\{\s*title:\s*"([^"]+)"\s*label:\s*"([^"]*)"')
EDGE = re.compile(r'edge:\s*\{\s*sourcename:\s*"([^"]+)"\s*targetname:\s*"([^"]+)"')
STACK = re.compile(r"\\n(\d+) bytes \(([a-z,]+)\)")


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def symbols(nm, elf):
    syms = {}
    for line in run([nm, "-S", "--defined-only", elf]).splitlines():
        parts = line.split()
        if len(parts) >= 3:
            syms[parts[-1]] = (parts[-2], int(parts[0], 16))
    return syms


def sections(size, elf):
    out = {}
    for line in run([size, "-A", elf]).splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0].startswith(".") and parts[1].isdigit():
            out[parts[0]] = int(parts[1])
    return out


def call_graph(objects):
    """Returns ({function: (frame bytes, qualifier)}, {function: set(callees)})."""
    frames, calls = {}, {}
    for obj in objects:
        ci = re.sub(r"\.o(bj)?$", "", obj) + ".ci"
        if not os.path.exists(ci):
            continue
        text = open(ci, encoding="utf-8", errors="replace").read()
        for title, label in NODE.findall(text):
            m = STACK.search(label)
            if m:
                frames[title] = (int(m.group(1)), m.group(2))
            else:
                frames.setdefault(title, None)  # external: no frame information here
        for src, dst in EDGE.findall(text):
            calls.setdefault(src, set()).add(dst)
    return frames, calls


def worst_depth(fn, frames, calls, stack, problems, library_frame):
    """Deepest stack use of fn and its callees: (bytes, path)."""
    if fn in stack:
        problems.append("recursion: " + " -> ".join(stack + [fn]))
        return 0, [fn]
    info = frames.get(fn)
    own = 0
    if fn == "__indirect_call":
        problems.append("call through a pointer in " + stack[-1])
    elif info is None:
        problems.append("library routine %s charged %d B" % (fn, library_frame))
        own = library_frame
    else:
        own, qual = info
        if "dynamic" in qual and "bounded" not in qual:
            problems.append("unbounded dynamic stack in " + fn)
    best, best_path = 0, []
    for callee in sorted(calls.get(fn, ())):
        d, p = worst_depth(callee, frames, calls, stack + [fn], problems, library_frame)
        if d > best:
            best, best_path = d, p
    return own + best, [fn] + best_path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--nm", required=True)
    ap.add_argument("--size", required=True)
    ap.add_argument("--report", required=True)
    ap.add_argument("--objects", nargs="*", default=[], help="object files of the image")
    ap.add_argument("--entry", default="main")
    ap.add_argument("--library-frame", type=int, default=128,
                    help="stack bytes charged to a routine without call-graph information")
    args = ap.parse_args()

    syms = symbols(args.nm, args.elf)
    secs = sections(args.size, args.elf)
    lines, errors = [], []
    name = os.path.basename(args.elf)

    imem = secs.get(".text", 0) + secs.get(".rodata", 0) + secs.get(".data", 0)
    dmem = secs.get(".data", 0) + secs.get(".bss", 0)
    stack_size = syms.get("__stack_size", ("A", 0))[1]
    lines.append("%s: code %d B, constants %d B, data %d B, bss %d B, reserved stack %d B"
                 % (name, secs.get(".text", 0), secs.get(".rodata", 0), secs.get(".data", 0),
                    secs.get(".bss", 0), stack_size))
    lines.append("%s: IMEM used %d B, DMEM used %d B + %d B stack" % (name, imem, dmem, stack_size))

    floats = sorted(s for s in syms if FLOAT_HELPER.match(s))
    if floats:
        errors.append("floating-point routines linked: " + ", ".join(floats))

    objects = args.objects
    frames, calls = call_graph(objects)
    problems = []
    depth, path = worst_depth(args.entry, frames, calls, [], problems, args.library_frame)
    # Static functions are titled "<source path>:<name>": keep the file name only.
    path = [os.path.basename(p) for p in path]
    lines.append("%s: worst-case stack from %s: %d B via %s" % (name, args.entry, depth, " -> ".join(path)))
    for p in sorted(set(problems)):
        lines.append("%s: stack analysis: %s" % (name, p))
    if not frames:
        errors.append("no call-graph information found (.ci files); was -fcallgraph-info=su used?")
    if depth > stack_size:
        errors.append("worst-case stack %d B exceeds the reserved %d B" % (depth, stack_size))
    unbounded = [p for p in problems if p.startswith(("recursion", "unbounded", "call through"))]
    errors.extend(unbounded)

    for e in errors:
        lines.append("%s: ERROR: %s" % (name, e))
    text = "\n".join(lines) + "\n"
    with open(args.report, "w", encoding="utf-8") as f:
        f.write(text)
    sys.stdout.write(text)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
