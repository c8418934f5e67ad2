#!/usr/bin/env bash
# Fails when any given binary links a libQt5* library: Qt5 and Qt6 in one process break,
# and Debian's VTK Qt module would bring Qt5 in.
# First proves the check can see Qt5 at all, on a library known to link it, when one exists.
set -u
known=/usr/lib/x86_64-linux-gnu/libvtkGUISupportQt-9.1.so.1
if [ -e "$known" ] && ! ldd "$known" | grep -q 'libQt5'; then
  echo "self-check failed: ldd shows no libQt5 in $known, so this check could not see one"; exit 1
fi
status=0
for bin in "$@"; do
  [ -e "$bin" ] || { echo "missing binary: $bin"; status=1; continue; }
  if out=$(ldd "$bin" 2>&1 | grep 'libQt5'); then
    echo "$bin links Qt5:"; echo "$out"; status=1
  else
    echo "ok: $(basename "$bin") links no Qt5 library"
  fi
done
exit $status
