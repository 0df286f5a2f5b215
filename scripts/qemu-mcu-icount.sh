#!/bin/sh
# qemu-mcu.sh with deterministic instruction counting (-icount shift=0): qemu-mcu-icount.sh TARGET ELF [ARGS...]
ETA_QEMU_ICOUNT=1 exec "$(dirname "$0")/qemu-mcu.sh" "$@"
