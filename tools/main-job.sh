#!/usr/bin/env bash
# The main job: builds the project and runs its headless end-to-end demonstration.
#
# Today that is the firmware path from source to the soft core: the rv32 image is
# linked and checked (size per block-RAM region, no floating point, worst-case stack),
# and the processor-in-the-loop programs run on an emulated rv32im core, natively
# cross-checked bit for bit. The headless firmware-in-the-loop simulation replaces it
# as soon as the simulator exists.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
cmake --preset native >/dev/null
cmake --build --preset native
echo
echo "== soft-core images"
cat build/native/softcore/firmware/target/*.report.txt
echo
echo "== processor-in-the-loop on qemu-system-riscv32"
ctest --test-dir build/native -L pil --output-on-failure -V 2>&1 | grep -E '^[0-9]+: (= |# |PASSED|FAILED|identical)|tests passed|tests failed'
