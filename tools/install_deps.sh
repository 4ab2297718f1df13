#!/bin/sh
# Installs the Debian packages the build, the tests and the plots need, only those missing.
# chromium: the status page's test renders it headless (tests/platform/operator).
# Called by the Makefile before every build; a no-op (one dpkg-query) once all are present.
# DEPS_EXTRA: more packages for one target (make cross-aarch64: the cross compiler, qemu-user).
set -eu
PACKAGES="cmake g++ make pkg-config libeigen3-dev libfreenect-dev libgtest-dev libgmock-dev \
libbenchmark-dev libtomlplusplus-dev nlohmann-json3-dev can-utils parallel python3 python3-matplotlib \
valgrind clang libsystemd-dev chromium ${DEPS_EXTRA:-}"

missing=""
for p in $PACKAGES; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done
[ -z "$missing" ] && exit 0

echo "aca: installing missing Debian packages:$missing"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "aca: cannot install$missing: not root and no sudo. Install them with apt-get and retry." >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
if ! { $SUDO apt-get update -q && $SUDO apt-get install -y -q $missing; }; then
  echo "aca: apt-get could not install$missing; install them by hand and retry." >&2
  exit 1
fi
