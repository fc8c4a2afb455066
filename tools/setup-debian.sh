#!/usr/bin/env bash
# Installs every Debian 12 package the project needs. Idempotent and non-interactive.
# Usage: sudo tools/setup-debian.sh   (or as root)
set -euo pipefail

packages=(
  # native build
  build-essential cmake ninja-build pkg-config git
  # simulator and host AI
  libeigen3-dev libode-dev
  # LCM (C/C++ library, lcm-gen and logplayer, Java for lcm-spy) and what its pkg-config needs
  liblcm-dev liblcm-bin liblcm-java libglib2.0-dev libjchart2d-java default-jdk-headless
  # tests and benchmarks
  libgtest-dev googletest libbenchmark-dev python3
  # fuzzing (libFuzzer ships with clang's runtime)
  clang libclang-rt-14-dev
  # soft-core cross-compiler, its C library, and the processor-in-the-loop emulator
  gcc-riscv64-unknown-elf picolibc-riscv64-unknown-elf qemu-system-misc
  # hygiene
  clang-format cppcheck
  # lcm-spy smoke test under a virtual display; multicast routes in a private namespace
  xvfb x11-apps x11-utils imagemagick iproute2 util-linux
  # league protocols (protobuf for C++ and Python)
  protobuf-compiler libprotobuf-dev python3-protobuf
  # field viewer (Boost.Beast, header-only) and its browser test
  libboost-dev chromium
  # figures, reports and tournaments
  python3-matplotlib python3-numpy python3-distributed
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${packages[@]}"
