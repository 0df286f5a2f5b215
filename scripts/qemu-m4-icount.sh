#!/bin/sh
# qemu-m4.sh with deterministic instruction counting (-icount shift=0).
ETA_QEMU_ICOUNT=1 exec "$(dirname "$0")/qemu-m4.sh" "$@"
