#!/usr/bin/env bash
# Installs the Debian packages eta needs, if any is missing. Runs apt-get as root, or through
# sudo; otherwise prints the exact command and fails.
set -euo pipefail
PACKAGES=(cmake make g++ clang libclang-rt-14-dev valgrind python3 libeigen3-dev doctest-dev pkg-config
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
  gcc-riscv64-unknown-elf picolibc-riscv64-unknown-elf qemu-system-misc
  coinor-cbc coinor-libcbc-dev nlohmann-json3-dev libcli11-dev cyclonedds-dev cyclonedds-tools iproute2 chromium fonts-dejavu-core)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
cmd="apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends ${missing[*]}"
echo "eta: installing missing packages: ${missing[*]}" >&2
if [ "$(id -u)" -eq 0 ]; then
  sh -c "$cmd"
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
  sudo sh -c "$cmd"
else
  echo "eta: cannot install packages without root. Run as root:" >&2
  echo "  $cmd" >&2
  exit 1
fi
