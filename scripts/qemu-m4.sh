#!/bin/sh
# Runs a semihosted Cortex-M4 ELF under QEMU (mps2-an386) with the given program arguments;
# the program's exit code becomes ours. A fault locks the CPU up (rc 134); timeout bounds a hang.
set -eu
elf=$1
shift
args="arg=$(basename "$elf")"
for a in "$@"; do
  args="$args,arg=$(printf '%s' "$a" | sed 's/,/,,/g')"
done
# ETA_QEMU_ICOUNT=1 adds -icount shift=0: 1 ns of virtual time per instruction (deterministic).
icount=""
[ "${ETA_QEMU_ICOUNT:-0}" = 1 ] && icount="-icount shift=0"
# shellcheck disable=SC2086
exec timeout "${ETA_QEMU_TIMEOUT:-600}" qemu-system-arm -M mps2-an386 -cpu cortex-m4 $icount -nographic \
  -monitor none -serial none -semihosting-config "enable=on,target=native,$args" -kernel "$elf"
