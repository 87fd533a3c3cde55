#!/usr/bin/env bash
# Build OpenSim 3.3 as SCONE runs it (tgeijten/opensim3-scone on Simbody 3.5.4, SCONE's BUILD.md)
# and netspec's OpenSim 3.3 worker against it: the `opensim3` referee backend.
#
#   scripts/opensim3/build.sh [PREFIX]      (default: ~/.cache/netspec/opensim3)
#
# SIMBODY_GIT / OPENSIM3_GIT name the sources (a URL or a local git directory); the commits are
# pinned below. Needs cmake, g++, LAPACK (Debian: apt-get install liblapack-dev). About 25 minutes
# on two cores; nothing is installed outside PREFIX. netspec finds the worker at
# PREFIX/bin/netspec_osim3_worker, or where NETSPEC_OSIM3_WORKER says.
set -euo pipefail
PREFIX="${1:-${NETSPEC_OSIM3_PREFIX:-$HOME/.cache/netspec/opensim3}}"
SIMBODY_GIT="${SIMBODY_GIT:-https://github.com/simbody/simbody.git}"
SIMBODY_REF="Simbody-3.5.4"
OPENSIM3_GIT="${OPENSIM3_GIT:-https://github.com/tgeijten/opensim3-scone.git}"
OPENSIM3_REF="ffa32e4"
JOBS="${JOBS:-$(nproc)}"
HERE="$(cd "$(dirname "$0")" && pwd)"
SRC="$PREFIX/src"
mkdir -p "$SRC"

fetch() {  # fetch URL REF DIR: the tree of REF, without the Windows binaries and manuals
    if [ ! -d "$3/.git" ]; then git clone -q --no-checkout "$1" "$3"; fi
    git -C "$3" sparse-checkout set --no-cone '/*' '!/Platform/Windows/' '!*.docx' '!*.pdf' '!*.dll' '!*.lib'
    git -C "$3" checkout -q "$2"
    # the manuals are installed but not needed: empty stand-ins let `make install` complete
    git -C "$3" ls-tree -r --name-only "$2" | grep -E '\.(pdf|docx)$' | while read -r f; do
        [ -e "$3/$f" ] || { mkdir -p "$3/$(dirname "$f")"; : > "$3/$f"; }
    done
}

if [ ! -f "$PREFIX/simbody/lib/libSimTKsimbody.so" ] && [ ! -f "$PREFIX/simbody/lib64/libSimTKsimbody.so" ]; then
    fetch "$SIMBODY_GIT" "$SIMBODY_REF" "$SRC/simbody"
    cmake -S "$SRC/simbody" -B "$SRC/simbody-build" -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_INSTALL_PREFIX="$PREFIX/simbody" -DBUILD_TESTING=OFF -DBUILD_EXAMPLES=OFF \
        -DBUILD_VISUALIZER=OFF -DBUILD_STATIC_LIBRARIES=OFF -DCMAKE_INSTALL_LIBDIR=lib
    cmake --build "$SRC/simbody-build" --parallel "$JOBS" --target install
fi

if [ ! -f "$PREFIX/opensim3/lib/libosimSimulation.so" ]; then
    fetch "$OPENSIM3_GIT" "$OPENSIM3_REF" "$SRC/opensim3"
    cmake -S "$SRC/opensim3" -B "$SRC/opensim3-build" -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_INSTALL_PREFIX="$PREFIX/opensim3" -DSIMBODY_HOME="$PREFIX/simbody" \
        -DBUILD_TESTING=OFF -DBUILD_PYTHON_WRAPPING=OFF -DBUILD_JAVA_WRAPPING=OFF
    cmake --build "$SRC/opensim3-build" --parallel "$JOBS" --target install
fi

cmake -S "$HERE" -B "$SRC/worker-build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$PREFIX" \
    -DOPENSIM3_HOME="$PREFIX/opensim3" -DSIMBODY_HOME="$PREFIX/simbody"
cmake --build "$SRC/worker-build" --parallel "$JOBS" --target install
echo "netspec OpenSim 3.3 worker: $PREFIX/bin/netspec_osim3_worker"
