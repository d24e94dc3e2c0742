#!/usr/bin/env bash
# ctest install.consumer: installs a build tree into a fresh prefix (`cmake --install --prefix`),
# checks the installed layout, then builds and runs against that prefix
#   c_program    with find_package(apmap) → apmap::capi, and with plain
#                `cc main.c $(pkg-config --cflags --libs apmap-nav)`;
#   cxx_program  with find_package(apmap) → apmap::locate, and with plain
#                `c++ -std=c++20 main.cc $(pkg-config --cflags --libs apmap)`;
# and compares their output with expected_c.txt / expected_cxx.txt. Exit 77 (ctest: skipped)
# only when a tool is missing. Work files stay in <build>/tests/consumer/work for inspection.
# Usage: run.sh BUILD_DIR GENERATOR C_COMPILER CXX_COMPILER LIBDIR
set -euo pipefail
build=$1 generator=$2 cc=$3 cxx=$4 libdir=$5
here=$(cd "$(dirname "$0")" && pwd)

for tool in pkg-config "$cc" "$cxx"; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "install.consumer: skipped: $tool not found (scripts/bootstrap installs it)"
    exit 77
  fi
done

work=$build/tests/consumer/work
prefix=$work/prefix
rm -rf "$work"
mkdir -p "$work"
fail() { echo "install.consumer: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" >"$work/install.log" || {
  cat "$work/install.log"; fail "cmake --install failed"; }
for f in bin/apmap include/apmap/capi/apmap_nav.h include/apmap/core/measurement.h \
         include/apmap/locate/method.h "$libdir"/libapmap_capi.a "$libdir"/libapmap_core.a \
         "$libdir"/cmake/apmap/apmapConfig.cmake "$libdir"/cmake/apmap/apmapConfigVersion.cmake \
         "$libdir"/cmake/apmap/apmapTargets.cmake "$libdir"/pkgconfig/apmap.pc \
         "$libdir"/pkgconfig/apmap-nav.pc; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done
# Relocatable: nothing installed may point back into the source or build tree.
if grep -rlF -e "$build" -e "$(cd "$here/../.." && pwd)/src" "$prefix/$libdir/cmake" "$prefix/$libdir/pkgconfig"; then
  fail "the files above name the build or source tree"
fi
"$prefix/bin/apmap" --help >"$work/apmap-help.txt" || fail "installed apmap --help failed"

# Configure and build one consumer with find_package(apmap) from $prefix only.
build_with_cmake() {
  local name=$1
  cmake -S "$here/$name" -B "$work/$name" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$work/$name.configure.log" 2>&1 || {
    cat "$work/$name.configure.log"; fail "$name: configure failed"; }
  grep -qxF "apmap_DIR:PATH=$prefix/$libdir/cmake/apmap" "$work/$name/CMakeCache.txt" ||
    fail "$name: found an apmap package outside $prefix ($(grep '^apmap_DIR' "$work/$name/CMakeCache.txt"))"
  cmake --build "$work/$name" >"$work/$name.build.log" 2>&1 || {
    cat "$work/$name.build.log"; fail "$name: build failed"; }
}

check_output() {  # program expected-file
  "$1" >"$1.out" || { cat "$1.out"; fail "$1 exited with status $?"; }
  diff -u "$here/$2" "$1.out" || fail "$1: output differs from $2"
}

build_with_cmake c_program
check_output "$work/c_program/c_consumer" expected_c.txt

export PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
flags=$(pkg-config --cflags --libs apmap-nav) || fail "pkg-config apmap-nav failed"
echo "$cc -std=c11 -Wall -Wextra -Werror main.c $flags -lm" >"$work/c_pkgconfig.command"
# shellcheck disable=SC2086  # $flags is a list of words
"$cc" -std=c11 -Wall -Wextra -Werror "$here/c_program/main.c" -o "$work/c_pkgconfig" $flags -lm ||
  fail "cc with pkg-config apmap-nav failed: $(cat "$work/c_pkgconfig.command")"
check_output "$work/c_pkgconfig" expected_c.txt

build_with_cmake cxx_program
check_output "$work/cxx_program/cxx_consumer" expected_cxx.txt

flags=$(pkg-config --cflags --libs apmap) || fail "pkg-config apmap failed"
echo "$cxx -std=c++20 main.cc $flags" >"$work/cxx_pkgconfig.command"
# shellcheck disable=SC2086
"$cxx" -std=c++20 "$here/cxx_program/main.cc" -o "$work/cxx_pkgconfig" $flags ||
  fail "c++ with pkg-config apmap failed: $(cat "$work/cxx_pkgconfig.command")"
check_output "$work/cxx_pkgconfig" expected_cxx.txt

echo "install.consumer: C and C++ consumers (find_package and pkg-config each) built against $prefix and ran as expected"
