#!/usr/bin/env bash
# Installs the pinned pymavlink (scripts/requirements-mavlink.txt) into the project-local
# .deps/pymavlink, without its run-time dependencies (fastcrc; lxml comes from Debian): the
# stack uses only its message definitions and its C generator, at build time. A --target
# directory keeps Debian's /usr/bin/python3 untouched (no --break-system-packages) and needs no
# venv. Idempotent: does nothing when the pinned version is already there.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
req="$here/requirements-mavlink.txt"
dest="$(cd "$here/.." && pwd)/.deps/pymavlink"
version="$(sed -nE 's/^pymavlink==([0-9.]+).*/\1/p' "$req")"
[ -n "$version" ] || { echo "install-pymavlink: no 'pymavlink==VERSION' line in $req" >&2; exit 1; }
if [ -d "$dest/pymavlink-$version.dist-info" ] && [ -f "$dest/pymavlink/generator/mavgen.py" ]; then
  echo "setup: pymavlink $version present in $dest"
  exit 0
fi
echo "setup: installing pymavlink $version into $dest"
rm -rf "$dest"
/usr/bin/python3 -m pip install --quiet --disable-pip-version-check --root-user-action=ignore --no-deps --only-binary=:all: \
  --require-hashes --target "$dest" -r "$req"
