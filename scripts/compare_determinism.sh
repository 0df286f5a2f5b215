#!/usr/bin/env bash
# Runs the determinism digest on the host (HOST_BUILD/bin/eta_digest) and on the emulated
# Cortex-M4 (M4_BUILD/bin/eta_m4_digest) and requires identical output, bit for bit.
set -euo pipefail
host_build=$1
m4_build=$2
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$host_build/bin/eta_digest" > "$tmp/host.txt"
"$here/qemu-m4.sh" "$m4_build/bin/eta_m4_digest" > "$tmp/m4.txt"
if ! diff -u "$tmp/host.txt" "$tmp/m4.txt" > "$tmp/diff.txt"; then
  echo "determinism: host and Cortex-M4 results differ:" >&2
  head -n 40 "$tmp/diff.txt" >&2
  exit 1
fi
echo "determinism: host and Cortex-M4 agree bit for bit on $(grep -c '' "$tmp/host.txt") lines ($(tail -n 1 "$tmp/host.txt"))"
