#!/bin/sh
# The Debian package as an integrator installs it (ctest `package`): builds the .deb, installs it
# with dpkg, runs the installed aca from a folder outside the source tree (no compiled-in source
# path), checks the shipped config and the systemd unit, and removes the package again.
# Usage: package_test.sh BUILD_DIR. Exit 77 (skipped) when not root or dpkg is missing.
set -eu
build=$(cd "$1" && pwd)
if [ "$(id -u)" -ne 0 ] || ! command -v dpkg >/dev/null 2>&1; then
  echo "package test: needs root and dpkg (it installs the package); skipped"
  exit 77
fi
if dpkg-query -W -f='${Status}' aca 2>/dev/null | grep -q "install ok installed"; then
  echo "package test: a package named aca is installed already; skipped (not touching it)"
  exit 77
fi
work=$(mktemp -d)
cleanup() { dpkg --purge aca >/dev/null 2>&1 || true; rm -rf "$work"; }
trap cleanup EXIT

(cd "$build" && cpack -G DEB -B "$work/cpack" >"$work/cpack.log" 2>&1) || { cat "$work/cpack.log"; exit 1; }
deb=$(ls "$work"/cpack/aca_*_*.deb)
echo "package: $(basename "$deb")"
dpkg-deb --info "$deb" | grep -E "Package|Version|Architecture|Depends"
dpkg-deb --contents "$deb" | grep -q "./etc/aca/aca.toml"
dpkg-deb --ctrl-tarfile "$deb" | tar -xO ./conffiles | grep -qx "/etc/aca/aca.toml"
dpkg -i "$deb" >"$work/dpkg.log" 2>&1 || { cat "$work/dpkg.log"; exit 1; }

cd "$work"
/usr/bin/aca --version
/usr/bin/aca check-config /etc/aca/aca.toml
systemd-analyze verify /lib/systemd/system/aca.service
# The installed binary finds its plot scripts and runs the paper scenario in the simulated cell.
/usr/bin/aca sim --scenario /usr/share/aca/scenarios/paper.toml --camera skeleton \
  --report "$work/paper.json" --plots "$work/plots" >"$work/sim.log" 2>&1 || { cat "$work/sim.log"; exit 1; }
ls "$work"/plots/*.png >/dev/null
# And starts as the controller, with simulated backends (this kernel has no CAN).
/usr/bin/aca run --config /usr/share/aca/config/sim.toml --no-rt --duration 1 \
  --report "$work/run.json" >"$work/run.log" 2>&1 || { cat "$work/run.log"; exit 1; }
grep -q '"final_state"' "$work/run.json"

dpkg --purge aca >/dev/null
[ ! -e /usr/bin/aca ] || { echo "package test: /usr/bin/aca left behind by dpkg --purge"; exit 1; }
echo "package test: installed, ran and removed"
