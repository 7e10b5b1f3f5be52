#!/usr/bin/env bash
# cmake --install into a fresh prefix, then what a user does with it: run the
# installed command, build a program of their own with find_package(jamscale)
# and run it, import the installed Python package.
#   tests/install/install_test.sh BUILD_DIR CONSUMER_SOURCE_DIR
set -euo pipefail
build=$1
consumer=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
fail() { echo "install test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" > "$work/install.log"
libdir=$(sed -n 's/^CMAKE_INSTALL_LIBDIR:PATH=//p' "$build/CMakeCache.txt")
for f in bin/jamscale include/jamscale/run.h include/jamscale/collapse.h include/jamscale/table.h \
         "$libdir"/libjamscale_sim.a "$libdir"/libjamscale_table.a "$libdir"/libjamscale_fit.a \
         "$libdir"/cmake/jamscale/jamscaleConfig.cmake "$libdir"/cmake/jamscale/jamscaleTargets.cmake \
         share/jamscale/scenes/demo.toml; do
  [ -e "$prefix/$f" ] || fail "cmake --install left out $f"
done

# The installed command, away from the checkout: its version, and the scenes beside it.
# (Output to files first: grep -q would close the pipe, and pipefail would report the writer's SIGPIPE.)
(cd "$work" && "$prefix/bin/jamscale" --version) > "$work/version.txt"
grep -q '^jamscale ' "$work/version.txt" || fail "jamscale --version says $(cat "$work/version.txt")"
(cd "$work" && "$prefix/bin/jamscale" scenes) > "$work/scenes.txt"
grep -q '^demo.toml' "$work/scenes.txt" || fail "jamscale scenes does not list the installed demo.toml"
"$prefix/bin/jamscale" scenes --help > "$work/scenes-help.txt"
grep -q "$prefix/share/jamscale/scenes" "$work/scenes-help.txt" ||
  fail "jamscale scenes does not default to $prefix/share/jamscale/scenes"

# A program of the user's own.
cmake -S "$consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
  > "$work/configure.log" || { cat "$work/configure.log"; fail "configuring against the installed tree"; }
cmake --build "$work/consumer" > "$work/build.log" || { cat "$work/build.log"; fail "building against the installed tree"; }
"$work/consumer/consumer" "$work/t.csv"

# The Python package, where it was built.
if [ -d "$prefix/lib/python3/dist-packages/jamscale" ]; then
  (cd "$work" && PYTHONPATH=$prefix/lib/python3/dist-packages /usr/bin/python3 -c \
    'import jamscale; print("python: jamscale", jamscale.__version__, "from", jamscale.__file__)') > "$work/python.txt"
  grep -q "from $prefix" "$work/python.txt" || fail "the installed Python package: $(cat "$work/python.txt")"
fi
echo "install test: passed ($prefix)"
