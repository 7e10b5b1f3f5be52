#!/usr/bin/env bash
# cpack -G DEB, then what apt would see and install: the two packages' names,
# their Depends (jamscale: the runtime libraries of Ceres, HDF5, GSL and
# OpenMPI; jamscale-dev: jamscale and the -dev packages find_package needs),
# their files, and the installed command run from where the package puts it.
#   tests/install/deb_test.sh BUILD_DIR
set -euo pipefail
build=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "deb test: $*" >&2; exit 1; }

(cd "$build" && cpack -G DEB -B "$work" > "$work/cpack.log") || { cat "$work/cpack.log"; fail "cpack -G DEB"; }
version=$(sed -n 's/^#define JAMSCALE_VERSION "\(.*\)"/\1/p' "$build/generated/version.h")
arch=$(dpkg --print-architecture)
deb=$work/jamscale_${version}_$arch.deb
dev=$work/jamscale-dev_${version}_$arch.deb
[ -f "$deb" ] && [ -f "$dev" ] || fail "expected jamscale_${version}_$arch.deb and jamscale-dev_..., got: $(ls "$work")"
[ "$(dpkg-deb -f "$deb" Package)" = jamscale ] || fail "package name $(dpkg-deb -f "$deb" Package)"

depends=$(dpkg-deb -f "$deb" Depends)
# Debian links Ceres statically (its exported target is libceres.a): its runtime libraries are glog and SuiteSparse's.
for lib in libgoogle-glog libcholmod libhdf5-103 libhdf5-cpp libgsl libopenmpi libgomp1 libtomlplusplus libc6 libstdc++6; do
  echo "$depends" | tr ',' '\n' | grep -q "^ *$lib" || fail "jamscale Depends lacks $lib: $depends"
done
dev_depends=$(dpkg-deb -f "$dev" Depends)
for pkg in "jamscale (= $version)" libceres-dev libhdf5-dev libgsl-dev libtomlplusplus-dev libeigen3-dev; do
  echo "$dev_depends" | tr ',' '\n' | grep -qF " $pkg" || echo "$dev_depends" | grep -qF "$pkg" ||
    fail "jamscale-dev Depends lacks $pkg: $dev_depends"
done

dpkg-deb -c "$deb" | awk '{print $6}' > "$work/files"
dpkg-deb -c "$dev" | awk '{print $6}' > "$work/dev-files"
for f in ./usr/bin/jamscale ./usr/share/jamscale/scenes/demo.toml ./usr/lib/python3/dist-packages/jamscale/__init__.py; do
  grep -qx "$f" "$work/files" || fail "jamscale lacks $f"
done
for f in ./usr/lib/cmake/jamscale/jamscaleConfig.cmake ./usr/include/jamscale/collapse.h ./usr/lib/libjamscale_fit.a; do
  grep -qx "$f" "$work/dev-files" || fail "jamscale-dev lacks $f"
done
! grep -q "^./usr/include" "$work/files" || fail "headers in the runtime package"

# Unpacked as dpkg would, under a root of its own.
# (Output to files first: grep -q would close the pipe, and pipefail would report the writer's SIGPIPE.)
dpkg-deb -x "$deb" "$work/root"
"$work/root/usr/bin/jamscale" --version > "$work/version.txt"
grep -q "^jamscale $version " "$work/version.txt" || fail "the packaged jamscale --version says $(cat "$work/version.txt")"
"$work/root/usr/bin/jamscale" scenes --help > "$work/scenes-help.txt"
grep -q "$work/root/usr/share/jamscale/scenes" "$work/scenes-help.txt" ||
  fail "the packaged jamscale does not default to its own scenes: $(grep -A1 -- --dir "$work/scenes-help.txt")"
"$work/root/usr/bin/jamscale" scenes > "$work/scenes.txt"
grep -q '^demo.toml' "$work/scenes.txt" || fail "the packaged jamscale lists no scenes"
echo "deb test: passed ($(basename "$deb"), $(basename "$dev"); Depends: $depends)"
