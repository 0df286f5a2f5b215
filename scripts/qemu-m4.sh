#!/bin/sh
# qemu-mcu.sh for the Cortex-M4F (mps2-an386): qemu-m4.sh ELF [ARGS...]
exec "$(dirname "$0")/qemu-mcu.sh" m4 "$@"
