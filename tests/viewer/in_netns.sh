#!/bin/sh
# Runs a command in a private network namespace with loopback up and a multicast route on it,
# so LCM's udpm:// works and touches nothing else on the machine. Needs root; exit 77 (ctest:
# skipped) otherwise.
#   in_netns.sh COMMAND [ARGS...]
if [ "$(id -u)" -ne 0 ]; then
  echo "in_netns.sh: needs root (unshare -n); skipped" >&2
  exit 77
fi
if ! unshare -n true 2>/dev/null; then
  echo "in_netns.sh: cannot make a network namespace here (unshare -n: a container without CAP_SYS_ADMIN?); skipped" >&2
  exit 77
fi
exec unshare -n /bin/sh -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec "$@"' in_netns "$@"
