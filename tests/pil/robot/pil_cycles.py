#!/usr/bin/env python3
"""Cycle bound of the worst robot tick on the soft core, from a PIL guest run.

The soft core retires one instruction per clock except multiply (MUL, MULH, MULHSU,
MULHU: 4 clocks) and divide (DIV, DIVU, REM, REMU: 34 clocks) (docs/firmware.md). The
guest reports the worst tick's retired instructions; this script runs the same guest
under qemu with every multiply and divide instruction traced (-d exec on exactly their
addresses, one instruction per translation block) and counts them per robot_step call.
The bound is

    cycles <= worst instructions + 3 * (most multiplies in a tick) + 33 * (most divides)

which is at least the worst tick's cycle count. It fails when the bound exceeds the
50,000 clocks of a 600 Hz tick at 30 MHz.

usage: pil_cycles.py OBJDUMP NM ELF QEMU [QEMU ARGS ...]   (QEMU ARGS end with -kernel)
"""
import os
import re
import subprocess
import sys
import tempfile

MUL = {"mul", "mulh", "mulhsu", "mulhu"}
DIV = {"div", "divu", "rem", "remu"}
EXTRA_MUL = 3
EXTRA_DIV = 33
TICK_CLOCKS = 50000


def main():
    objdump, nm, elf = sys.argv[1:4]
    qemu = sys.argv[4:]
    kinds = {}
    for line in subprocess.run([objdump, "-d", elf], check=True, capture_output=True, text=True).stdout.splitlines():
        f = line.split("\t")
        if len(f) >= 3 and f[0].strip().endswith(":"):
            op = f[2].strip().split()[0] if f[2].strip() else ""
            if op in MUL or op in DIV:
                kinds[int(f[0].strip()[:-1], 16)] = "m" if op in MUL else "d"
    step = None
    for line in subprocess.run([nm, elf], check=True, capture_output=True, text=True).stdout.splitlines():
        p = line.split()
        if len(p) == 3 and p[2] == "robot_step":
            step = int(p[0], 16)
    if step is None or not kinds:
        print("pil_cycles: robot_step or the multiply/divide instructions not found")
        return 1
    ranges = ",".join("0x%x+4" % a for a in [step] + sorted(kinds))
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "exec.log")
        cmd = qemu[:-1] + ["-singlestep", "-d", "exec,nochain", "-dfilter", ranges, "-D", log, qemu[-1], elf]
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        with open(log) as f:
            trace = f.read()
    out = run.stdout + run.stderr
    m = re.search(r"# robot_step_instructions_worst_adversarial (\d+)", out)
    if not m:
        print(out[-2000:])
        print("pil_cycles: the guest did not report its worst tick")
        return 1
    worst = int(m.group(1))
    most = {"m": 0, "d": 0}
    now = None
    for pc in re.findall(r"Trace \d+: 0x[0-9a-f]+ \[[0-9a-f]+/([0-9a-f]+)/", trace):
        a = int(pc, 16)
        if a == step:
            if now:
                most = {k: max(most[k], now[k]) for k in most}
            now = {"m": 0, "d": 0}
        elif now is not None and a in kinds:
            now[kinds[a]] += 1
    if now:
        most = {k: max(most[k], now[k]) for k in most}
    bound = worst + EXTRA_MUL * most["m"] + EXTRA_DIV * most["d"]
    print("# worst_tick_instructions %d" % worst)
    print("# most_multiplies_per_tick %d" % most["m"])
    print("# most_divides_per_tick %d" % most["d"])
    print("# worst_tick_cycles_bound %d (of %d)" % (bound, TICK_CLOCKS))
    return 0 if run.returncode == 0 and bound < TICK_CLOCKS else 1


if __name__ == "__main__":
    sys.exit(main())
