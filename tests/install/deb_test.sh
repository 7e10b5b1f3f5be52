#!/usr/bin/env bash
# cpack -G DEB, then what apt would see and install: the package's name, its
# Depends (the runtime libraries of Ceres, HDF5, GSL and OpenMPI), its files,
# and the installed command run from where the package puts it.
#   tests/install/deb_test.sh BUILD_DIR
set -euo pipefail
build=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "deb test: $*" >&2; exit 1; }

(cd "$build" && cpack -G DEB -B "$work" > "$work/cpack.log") || { cat "$work/cpack.log"; fail "cpack -G DEB"; }
deb=$(ls "$work"/jamscale_*_*.deb)
version=$(sed -n 's/^#define JAMSCALE_VERSION "\(.*\)"/\1/p' "$build/generated/version.h")
[ "$(basename "$deb")" = "jamscale_${version}_$(dpkg --print-architecture).deb" ] || fail "package named $(basename "$deb")"
depends=$(dpkg-deb -f "$deb" Depends)
# Debian links Ceres statically (its exported target is libceres.a): its runtime libraries are glog and SuiteSparse's.
for lib in libgoogle-glog libcholmod libhdf5-103 libhdf5-cpp libgsl libopenmpi libgomp1 libtomlplusplus libc6 libstdc++6; do
  echo "$depends" | tr ',' '\n' | grep -q "^ *$lib" || fail "Depends lacks $lib: $depends"
done
dpkg-deb -c "$deb" | awk '{print $6}' > "$work/files"
for f in ./usr/bin/jamscale ./usr/lib/cmake/jamscale/jamscaleConfig.cmake ./usr/include/jamscale/collapse.h \
         ./usr/share/jamscale/scenes/demo.toml; do
  grep -qx "$f" "$work/files" || fail "the package lacks $f"
done
# Unpacked as dpkg would, under a root of its own.
dpkg-deb -x "$deb" "$work/root"
# (Output to files first: grep -q would close the pipe, and pipefail would report the writer's SIGPIPE.)
"$work/root/usr/bin/jamscale" --version > "$work/version.txt"
grep -q "^jamscale $version " "$work/version.txt" || fail "the packaged jamscale --version says $(cat "$work/version.txt")"
"$work/root/usr/bin/jamscale" scenes > "$work/scenes.txt"
grep -q '^demo.toml' "$work/scenes.txt" || fail "the packaged jamscale lists no scenes"
echo "deb test: passed ($(basename "$deb"); Depends: $depends)"
