#!/bin/sh
# Runs a semihosted MCU image under QEMU with the given program arguments; the program's exit
# code becomes ours. A fault locks the CPU up (rc 134 on Arm); timeout bounds a hang.
#   qemu-mcu.sh TARGET ELF [ARGS...]     TARGET: m4 (mps2-an386), m7 (mps2-an500), rv32 (virt),
#                                        stm32f405 (netduinoplus2)
# ETA_QEMU_ICOUNT=1 adds -icount shift=0: 1 ns of virtual time per instruction (deterministic).
set -eu
target=$1
elf=$2
shift 2
# The semihosted command line: newlib (Arm) takes its first word as argv[0]; picolibc (RISC-V)
# supplies argv[0] itself. RISC-V semihosting output goes to the console chardev (stdout here).
case "$target" in
  m4) qemu="qemu-system-arm -M mps2-an386 -cpu cortex-m4" args="arg=$(basename "$elf")" ;;
  m7) qemu="qemu-system-arm -M mps2-an500 -cpu cortex-m7" args="arg=$(basename "$elf")" ;;
  stm32f405) qemu="qemu-system-arm -M netduinoplus2" args="arg=$(basename "$elf")" ;;
  rv32) qemu="qemu-system-riscv32 -M virt -bios none -chardev stdio,id=eta_semihosting" args="chardev=eta_semihosting" ;;
  *) echo "qemu-mcu.sh: unknown target '$target' (m4, m7, rv32, stm32f405)" >&2; exit 2 ;;
esac
for a in "$@"; do
  args="$args,arg=$(printf '%s' "$a" | sed 's/,/,,/g')"
done
icount=""
[ "${ETA_QEMU_ICOUNT:-0}" = 1 ] && icount="-icount shift=0"
# shellcheck disable=SC2086
exec timeout "${ETA_QEMU_TIMEOUT:-600}" $qemu $icount -nographic \
  -monitor none -serial none -semihosting-config "enable=on,target=native,$args" -kernel "$elf"
