#!/usr/bin/env bash
# Installs what shadelab needs on Debian 12 / Ubuntu 22.04+ and builds the shaderc archive the Rust crate links.
#
# Debian splits shaderc: its libshaderc_combined.a lacks glslang and SPIRV-Tools, and libshaderc.so does not
# pull them in, so the shaderc crate's system-library path fails to link. This script merges Debian's
# libshaderc_combined.a with glslang's and SPIRV-Tools' static archives (an `ar -M` script) into one archive under
# $SHADERC_PREFIX (default /usr/local/lib/shadelab-shaderc), which .cargo/config.toml points SHADERC_LIB_DIR at.
# The merge takes about a second; building shaderc from source instead takes ~9 minutes a profile.
set -euo pipefail

prefix=${SHADERC_PREFIX:-/usr/local/lib/shadelab-shaderc}
packages=(
  mesa-vulkan-drivers libvulkan1 libvulkan-dev vulkan-validationlayers vulkan-tools
  libshaderc-dev glslang-dev spirv-tools
  xvfb weston fonts-dejavu-core g++
)

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo=sudo; fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

libdir=/usr/lib/$(dpkg-architecture -qDEB_HOST_MULTIARCH 2>/dev/null || echo x86_64-linux-gnu)
archives=(
  libshaderc_combined.a
  libglslang.a libMachineIndependent.a libGenericCodeGen.a libOSDependent.a libOGLCompiler.a libSPIRV.a
  libglslang-default-resource-limits.a libHLSL.a
  libSPIRV-Tools-opt.a libSPIRV-Tools.a
)
script="CREATE $prefix/libshaderc_combined.a"
for a in "${archives[@]}"; do
  if [ -f "$libdir/$a" ]; then
    script+=$'\n'"ADDLIB $libdir/$a"
  elif [ "$a" = libshaderc_combined.a ] || [ "$a" = libglslang.a ] || [ "$a" = libSPIRV-Tools.a ]; then
    echo "error: $libdir/$a is missing — is libshaderc-dev / glslang-dev / spirv-tools installed?" >&2
    exit 1
  fi
done
script+=$'\nSAVE\nEND'

stamp="$prefix/.inputs"
inputs=$(cd "$libdir" && ls -l --time-style=+%s "${archives[@]}" 2>/dev/null | awk '{print $5, $6, $7}')
if [ -f "$prefix/libshaderc_combined.a" ] && [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$inputs" ]; then
  echo "shaderc archive up to date: $prefix/libshaderc_combined.a"
  exit 0
fi
$sudo mkdir -p "$prefix"
tmp=$(mktemp)
printf '%s\n' "$script" > "$tmp"
$sudo rm -f "$prefix/libshaderc_combined.a"
$sudo ar -M < "$tmp"
rm -f "$tmp"
printf '%s' "$inputs" | $sudo tee "$stamp" > /dev/null
echo "merged shaderc archive: $prefix/libshaderc_combined.a"
