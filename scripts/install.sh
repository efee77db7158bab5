#!/usr/bin/env bash
# Builds knotwork in release mode and installs it into a prefix the way a packager would:
#   PREFIX/lib/libknotwork.so.MAJOR.MINOR.PATCH (+ .so.MAJOR and .so links), libknotwork.a
#   PREFIX/include/knotwork.h
#   PREFIX/lib/cmake/knotwork/knotwork{Config,ConfigVersion}.cmake  -> find_package(knotwork)
#   PREFIX/lib/pkgconfig/knotwork.pc                                -> pkg-config knotwork
#   PREFIX/bin/knotwork                                             the command-line tool
# Usage: scripts/install.sh [PREFIX]   (default: ./dist)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
prefix="${1:-$root/dist}"
mkdir -p "$prefix"
prefix="$(cd "$prefix" && pwd)"

version="$(grep -m1 '^version' "$root/Cargo.toml" | sed -E 's/.*"(.*)".*/\1/')"
major="${version%%.*}"
(cd "$root" && cargo build --release --lib --bin knotwork --quiet)
target="${CARGO_TARGET_DIR:-$root/target}/release"

libdir="$prefix/lib"
mkdir -p "$libdir/cmake/knotwork" "$libdir/pkgconfig" "$prefix/include" "$prefix/bin"
install -m 0755 "$target/libknotwork.so" "$libdir/libknotwork.so.$version"
ln -sf "libknotwork.so.$version" "$libdir/libknotwork.so.$major"
ln -sf "libknotwork.so.$major" "$libdir/libknotwork.so"
install -m 0644 "$target/libknotwork.a" "$libdir/libknotwork.a"
install -m 0644 "$root/include/knotwork.h" "$prefix/include/knotwork.h"
install -m 0755 "$target/knotwork" "$prefix/bin/knotwork"

# System libraries the Rust static library needs (rustc --print native-static-libs).
static_libs="-lgcc_s -lutil -lrt -lpthread -lm -ldl -lc"

cat > "$libdir/cmake/knotwork/knotworkConfig.cmake" <<CMAKE
# knotwork $version: imported targets knotwork::knotwork (shared) and knotwork::knotwork_static.
# Relocatable: paths are derived from this file's location.
get_filename_component(_kw_prefix "\${CMAKE_CURRENT_LIST_DIR}/../../.." ABSOLUTE)
if(NOT TARGET knotwork::knotwork)
  add_library(knotwork::knotwork SHARED IMPORTED)
  set_target_properties(knotwork::knotwork PROPERTIES
    IMPORTED_LOCATION "\${_kw_prefix}/lib/libknotwork.so.$version"
    IMPORTED_SONAME "libknotwork.so.$major"
    INTERFACE_INCLUDE_DIRECTORIES "\${_kw_prefix}/include")
endif()
if(NOT TARGET knotwork::knotwork_static)
  add_library(knotwork::knotwork_static STATIC IMPORTED)
  set_target_properties(knotwork::knotwork_static PROPERTIES
    IMPORTED_LOCATION "\${_kw_prefix}/lib/libknotwork.a"
    INTERFACE_INCLUDE_DIRECTORIES "\${_kw_prefix}/include"
    INTERFACE_LINK_LIBRARIES "gcc_s;util;rt;pthread;m;dl")
endif()
set(knotwork_VERSION "$version")
set(knotwork_INCLUDE_DIRS "\${_kw_prefix}/include")
set(knotwork_LIBRARIES knotwork::knotwork)
unset(_kw_prefix)
CMAKE

cat > "$libdir/cmake/knotwork/knotworkConfigVersion.cmake" <<CMAKE
# Compatible when the major versions agree and the installed version is not older.
set(PACKAGE_VERSION "$version")
if(PACKAGE_FIND_VERSION_MAJOR STREQUAL "$major" AND NOT PACKAGE_FIND_VERSION VERSION_GREATER PACKAGE_VERSION)
  set(PACKAGE_VERSION_COMPATIBLE TRUE)
  if(PACKAGE_FIND_VERSION STREQUAL PACKAGE_VERSION)
    set(PACKAGE_VERSION_EXACT TRUE)
  endif()
elseif(NOT PACKAGE_FIND_VERSION)
  set(PACKAGE_VERSION_COMPATIBLE TRUE)
else()
  set(PACKAGE_VERSION_COMPATIBLE FALSE)
endif()
CMAKE

cat > "$libdir/pkgconfig/knotwork.pc" <<PC
prefix=$prefix
libdir=\${prefix}/lib
includedir=\${prefix}/include

Name: knotwork
Description: Geometric-modeling kernel (NURBS curves, surfaces, subdivision, intersection), C ABI
Version: $version
Libs: -L\${libdir} -lknotwork
Libs.private: $static_libs
Cflags: -I\${includedir}
PC
echo "knotwork $version installed into $prefix"
