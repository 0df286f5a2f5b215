#!/usr/bin/env bash
# Runs the determinism digest on the host (HOST_BUILD/bin/eta_digest) and on each emulated MCU
# (BUILD/bin/eta_mcu_digest under QEMU) and requires identical output, bit for bit.
#   compare_determinism.sh HOST_BUILD TARGET=BUILD [TARGET=BUILD ...]    TARGET: m4, m7, rv32
set -euo pipefail
host_build=$1
shift
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$host_build/bin/eta_digest" > "$tmp/host.txt"
names=host
for pair in "$@"; do
  target=${pair%%=*}
  build=${pair#*=}
  "$here/qemu-mcu.sh" "$target" "$build/bin/eta_mcu_digest" > "$tmp/$target.txt"
  if ! diff -u "$tmp/host.txt" "$tmp/$target.txt" > "$tmp/diff.txt"; then
    echo "determinism: host ($host_build) and $target ($build) results differ:" >&2
    head -n 40 "$tmp/diff.txt" >&2
    exit 1
  fi
  names="$names, $target"
done
echo "determinism: $names agree bit for bit on $(grep -c '' "$tmp/host.txt") lines ($(tail -n 1 "$tmp/host.txt"))"
