#!/usr/bin/env bash
# Type-checks shadelab for macOS on Apple silicon (aarch64-apple-darwin): the window's Metal surface (ash-window's
# AppKit path), the portability instance and device, and every cfg that differs from Linux. It cannot run or link
# here (no macOS SDK, no MoltenVK), so C and C++ in dependencies (nv-flip's FLIP) are not compiled: a stand-in
# compiler writes empty objects, and only Rust is checked. Where the target's standard library cannot be
# installed, the check says so and is skipped.
set -euo pipefail
cd "$(dirname "$0")/.."

target=aarch64-apple-darwin
if ! rustup target list --installed 2>/dev/null | grep -qx "$target"; then
  if ! rustup target add "$target"; then
    echo "macOS check skipped: rustup cannot install the $target standard library on this machine"
    exit 0
  fi
fi

shim=$(mktemp -d)
trap 'rm -rf "$shim"' EXIT
cat > "$shim/cc" <<'SHIM'
#!/bin/sh
# Stands in for a macOS C/C++ compiler: writes an empty object where one was asked for (`-o FILE`, or `-FoFILE`
# should the build take it for MSVC), and says it is clang when asked to preprocess cc-rs's family probe, so the
# build passes it clang's flags.
while [ $# -gt 0 ]; do
  case "$1" in
    -E) echo clang ;;
    -o) : > "$2" ;;
    -Fo*) : > "${1#-Fo}" ;;
  esac
  shift
done
SHIM
chmod +x "$shim/cc"

CC_aarch64_apple_darwin="$shim/cc" CXX_aarch64_apple_darwin="$shim/cc" \
  cargo check --locked --target "$target" --lib --bins
echo "macOS ($target): shadelab type-checks (Rust only; C/C++ of dependencies not compiled)"
