#!/bin/sh
# deps.sh GROUP... - install the Debian packages a make target needs, once.
# The one list of rlarm's packages. Groups:
#   build    gcc and make (present on this machine kind; checked, not installed)
#   check    the unit tests and their tools
#   firmware the Cortex-M and RISC-V cross compilers (and numpy, for the exporter)
#   pil      qemu (Arm and RISC-V) for the processor-in-the-loop tests
#   figures  numpy and gnuplot
#   fuzz     clang with libFuzzer
#   coverage gcovr, for the branch coverage of firmware/
set -eu

pkgs_build="gcc make"
pkgs_check="check pkg-config python3-numpy python3-pytest gnuplot-nox valgrind cppcheck clang-tidy"
pkgs_firmware="gcc-arm-none-eabi libnewlib-arm-none-eabi gcc-riscv64-unknown-elf python3-numpy"
pkgs_pil="qemu-system-arm qemu-system-misc"
pkgs_figures="python3-numpy gnuplot-nox"
pkgs_fuzz="clang"
pkgs_coverage="gcovr"

want=""
for g in "$@"; do
    eval "list=\${pkgs_$g:-}"
    [ -n "$list" ] || { echo "deps.sh: unknown group '$g' (build check firmware pil figures fuzz coverage)" >&2; exit 2; }
    want="$want $list"
done

missing=""
for p in $want; do
    case " $missing " in *" $p "*) continue ;; esac
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing="$missing $p"
done
[ -z "$missing" ] && exit 0

if [ "$(id -u)" != 0 ]; then
    echo "deps.sh: missing Debian packages:$missing (run as root, or: apt-get install -y$missing)" >&2
    exit 1
fi
echo "deps.sh: installing$missing" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq >/dev/null
# shellcheck disable=SC2086
apt-get install -y -qq $missing >/dev/null
