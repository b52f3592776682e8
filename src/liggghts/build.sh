#!/usr/bin/env bash
# Build LIGGGHTS-PUBLIC 3.8.0 from Debian's own source package (bookworm,
# 3.8.0+repack1, the version of the installed `liggghts`) as a serial shared
# library (MPI stubs, no VTK, no JPEG) with this project's styles
# (src/liggghts/styles) and patches (src/liggghts/patches), into a cache.
#
#   src/liggghts/build.sh                  build, or reuse the cached build
#   src/liggghts/build.sh --print-library  print the cached library's path (exit 1 if not built)
#
# Cache: ${FIBERDT_LIGGGHTS_CACHE:-<checkout>/.cache/liggghts}. A build is
# stored under <cache>/<key>/ where key = sha256 over the source tarball's
# sha256, this script, the patches and the style files; a second run with
# the same inputs reuses it. Several clones may share one cache (builds are
# serialised with a lock). <cache>/tree-<tree key>/ keeps the patched source
# and the object files (tree key: tarball, patches, compiler and CMake
# options), so a change of a style file recompiles only what depends on it.
#
# The source: `apt-get source --print-uris` names the .dsc and the orig
# tarball with their SHA-256 from the signed Sources index (a deb-src entry
# for the running suite is added when missing, as root or through sudo);
# both are fetched and the tarball is checked against the .dsc. Without root
# (or on another suite) the same two files come from the Debian pool,
# checked against the hashes pinned below. The Debian patch tarball
# (-9.debian.tar.xz) is neither needed nor fetched.
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
REPO=$(cd "$HERE/../.." && pwd)
CACHE=${FIBERDT_LIGGGHTS_CACHE:-$REPO/.cache/liggghts}
JOBS=${FIBERDT_LIGGGHTS_JOBS:-2}

SOURCE_VERSION=3.8.0+repack1-9
DSC=liggghts_3.8.0+repack1-9.dsc
DSC_SHA256=220d4079e1b00b034feda42e04cb340f61b1db47ba3e48a24233e079c2d43ed6
ORIG=liggghts_3.8.0+repack1.orig.tar.xz
ORIG_SHA256=c18721d9a870c5170f03b91e4f1ffe13335c66ed1f0ff2c64ebd3be91c37867a
POOL_URL=http://deb.debian.org/debian/pool/main/l/liggghts
TOP=LIGGGHTS-PUBLIC-3.8.0
APT_SOURCE_FILE=/etc/apt/sources.list.d/fiberdt-liggghts-src.sources
# The upstream CMakeLists' own flags for GCC (it uses them when none are given),
# stated here so that CXXFLAGS in the environment cannot change the build, plus
# -ffp-contract=off: GCC would otherwise fuse a*b+c into one FMA where the
# target has it (aarch64; x86-64's baseline has none, so nothing changes here),
# and compute fiber/vibration would no longer equal the Python meter to the bit.
CXX_FLAGS="-O2 -funroll-loops -fstrict-aliasing -ffp-contract=off -Wall -Wno-uninitialized -std=c++11 -Wno-literal-suffix -fPIC"
C_FLAGS="-O2 -ffp-contract=off -fPIC"
CMAKE_OPTIONS="-G Ninja -DCMAKE_BUILD_TYPE= -DCMAKE_DISABLE_FIND_PACKAGE_MPI=ON -DCMAKE_DISABLE_FIND_PACKAGE_VTK=ON -DCMAKE_DISABLE_FIND_PACKAGE_JPEG=ON -Wno-dev"

say() { echo "liggghts build: $*"; }
die() { echo "liggghts build: error: $*" >&2; exit 1; }
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
sha256() { sha256sum "$1" | cut -d' ' -f1; }

# --- cache keys ------------------------------------------------------------
# The library's key: the tarball, this script, the patches, the styles. The
# kept tree's key: what its objects depend on besides the styles (tarball,
# patches, compiler and CMake options), so that an edit of this script that
# does not change them relinks in seconds instead of recompiling everything.
style_files() { (cd "$HERE" && find styles -maxdepth 1 -type f \( -name '*.h' -o -name '*.cpp' -o -name '*.whitelist' \) | LC_ALL=C sort); }
tree_key_lines() {
    echo "orig $ORIG_SHA256"
    echo "options $CXX_FLAGS | $C_FLAGS | $CMAKE_OPTIONS"
    local f
    for f in $(cd "$HERE" && ls patches/*.patch | LC_ALL=C sort); do echo "$(sha256 "$HERE/$f") $f"; done
}
key_lines() {
    tree_key_lines
    local f
    for f in build.sh $(style_files); do echo "$(sha256 "$HERE/$f") $f"; done
}
# Fixed now: files edited while the build runs do not change what it records.
KEY_LINES=$(key_lines)
KEY=$(echo "$KEY_LINES" | sha256sum | cut -d' ' -f1)
BASE_KEY=$(tree_key_lines | sha256sum | cut -d' ' -f1)
OUT=$CACHE/$KEY
LIBRARY=$OUT/lib/libliggghts.so

if [ "${1:-}" = --print-library ]; then
    [ -f "$OUT/complete" ] || die "no LIGGGHTS build for these sources in $CACHE (run \`make setup\`)"
    echo "$LIBRARY"
    exit 0
fi
[ $# -eq 0 ] || die "unknown argument $1 (usage: build.sh [--print-library])"

if [ -f "$OUT/complete" ]; then
    say "reusing the cached library $LIBRARY (key ${KEY:0:12}, no rebuild)"
    exit 0
fi

for tool in cmake ninja g++ gcc patch tar xz curl flock; do
    command -v "$tool" >/dev/null || die "$tool is not installed (Debian: cmake ninja-build g++ patch xz-utils curl; see README)"
done
mkdir -p "$CACHE"
exec 9>"$CACHE/build.lock"
flock 9
if [ -f "$OUT/complete" ]; then  # built by another clone while we waited
    say "reusing the cached library $LIBRARY (key ${KEY:0:12}, no rebuild)"
    exit 0
fi

# --- source ----------------------------------------------------------------
if [ "$(id -u)" -eq 0 ]; then SUDO=""; elif command -v sudo >/dev/null; then SUDO=sudo; else SUDO=none; fi

# "URI NAME SIZE SHA256:HEX" lines of the .dsc and the orig tarball, from
# apt's index (nothing if the index has no such source package).
apt_uris() {
    { apt-get source --print-uris -q "liggghts=$SOURCE_VERSION" 2>/dev/null || true; } |
        awk -v dsc="$DSC" -v orig="$ORIG" '$2 == dsc || $2 == orig { gsub("\047", ""); print }'
}

# Make apt's index know the source package: add a deb-src entry for the
# running suite if none serves it yet, then update the index.
apt_index_with_sources() {
    [ "$(apt_uris | wc -l)" -eq 2 ] && return 0
    [ "$SUDO" != none ] || return 1
    local suite
    suite=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
    [ -n "$suite" ] || return 1
    if [ ! -e "$APT_SOURCE_FILE" ]; then
        say "adding the deb-src entry $APT_SOURCE_FILE (suite $suite)"
        printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: %s\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
            "$suite" | $SUDO tee "$APT_SOURCE_FILE" >/dev/null || return 1
    fi
    $SUDO apt-get update -q >/dev/null || return 1
    [ "$(apt_uris | wc -l)" -eq 2 ]
}

fetch_source() {
    local dl=$CACHE/download
    if [ -f "$dl/$ORIG" ] && [ "$(sha256 "$dl/$ORIG")" = "$ORIG_SHA256" ] && [ -f "$dl/$DSC" ]; then
        return 0
    fi
    local start tmp uris line uri name hash expected
    start=$(now)
    tmp=$(mktemp -d "$CACHE/download.tmp.XXXXXX")
    if apt_index_with_sources; then
        uris=$(apt_uris)
        say "source package liggghts $SOURCE_VERSION named by apt-get source"
    else
        uris="$POOL_URL/$DSC $DSC 0 SHA256:$DSC_SHA256
$POOL_URL/$ORIG $ORIG 0 SHA256:$ORIG_SHA256"
        say "no apt source index for liggghts $SOURCE_VERSION (needs root); fetching from the Debian pool, checked against the pinned SHA-256"
    fi
    while read -r uri name _ hash; do
        case $name in "$DSC") expected=$DSC_SHA256 ;; "$ORIG") expected=$ORIG_SHA256 ;; *) continue ;; esac
        [ "${hash#SHA256:}" = "$expected" ] || die "apt names $name with $hash, expected SHA256:$expected (another source version?)"
        curl -fsSL --retry 3 -o "$tmp/$name" "$uri" || die "cannot download $uri"
        [ "$(sha256 "$tmp/$name")" = "$expected" ] || die "$name from $uri does not have SHA-256 $expected"
    done <<<"$uris"
    [ -f "$tmp/$DSC" ] && [ -f "$tmp/$ORIG" ] || die "apt-get source did not name $DSC and $ORIG"
    # The tarball's checksum as the .dsc states it.
    hash=$(awk '/^Checksums-Sha256:/ { s = 1; next } /^[^ ]/ { s = 0 } s && $3 == "'"$ORIG"'" { print $1 }' "$tmp/$DSC")
    [ "$hash" = "$(sha256 "$tmp/$ORIG")" ] || die "$ORIG does not match the SHA-256 in $DSC"
    mkdir -p "$dl"
    mv "$tmp/$DSC" "$tmp/$ORIG" "$dl/"
    rmdir "$tmp"
    DOWNLOAD_SECONDS=$(since "$start")
    say "downloaded $DSC and $ORIG ($(stat -c %s "$dl/$ORIG") bytes) in $DOWNLOAD_SECONDS s; SHA-256 matches the .dsc"
}

DOWNLOAD_SECONDS="cached"
fetch_source

# --- patched source tree (kept: its objects make a style change cheap) -----
TREE=$CACHE/tree-$BASE_KEY
SRC=$TREE/$TOP/src
if [ ! -f "$TREE/prepared" ]; then
    rm -rf "$TREE"
    mkdir -p "$TREE"
    tar -xJf "$CACHE/download/$ORIG" -C "$TREE"
    for p in $(cd "$HERE" && ls patches/*.patch | LC_ALL=C sort); do
        patch -d "$TREE/$TOP" -p1 --batch --forward --quiet <"$HERE/$p" || die "patch $p does not apply"
        say "applied $p"
    done
    touch "$TREE/prepared"
fi
# CMake and ninja record absolute paths: a tree that was moved (a cache
# copied elsewhere) is configured and compiled afresh.
if [ "$(cat "$TREE/build/location" 2>/dev/null)" != "$TREE" ]; then
    rm -rf "$TREE/build"
    mkdir -p "$TREE/build"
    echo "$TREE" >"$TREE/build/location"
fi
# The project's styles go into src/ before the style headers are generated
# (Make.sh style, run by the build, scans src/*.h for BondStyle(...) etc.).
if [ -f "$TREE/installed-styles" ]; then
    while read -r f; do rm -f "$SRC/$f"; done <"$TREE/installed-styles"
fi
: >"$TREE/installed-styles"
for f in $(style_files); do
    cp -p "$HERE/$f" "$SRC/"
    basename "$f" >>"$TREE/installed-styles"
done
# The build regenerates them too (target GenerateHeaders), but ninja decides
# what is out of date before that runs: generated here first, a changed list
# of styles recompiles the files that include it (force.cpp, modify.cpp, ...).
(cd "$SRC" && sh Make.sh style && sh Make.sh models) >"$TREE/styles.log" 2>&1 ||
    die "generating the style headers failed (log: $TREE/styles.log)"

# --- build -----------------------------------------------------------------
start=$(now)
say "building in $TREE with $JOBS jobs (log: $TREE/build.log)"
{
    # shellcheck disable=SC2086  # CMAKE_OPTIONS is a list of words
    cmake -S "$SRC" -B "$TREE/build" $CMAKE_OPTIONS \
        -DCMAKE_CXX_FLAGS="$CXX_FLAGS" -DCMAKE_C_FLAGS="$C_FLAGS" &&
        ninja -C "$TREE/build" -j "$JOBS" liggghts_shared
} >"$TREE/build.log" 2>&1 || { tail -n 40 "$TREE/build.log" >&2; die "build failed (full log: $TREE/build.log)"; }
BUILD_SECONDS=$(since "$start")

stage=$(mktemp -d "$CACHE/$KEY.tmp.XXXXXX")
chmod 755 "$stage"  # readable by every clone sharing the cache
mkdir -p "$stage/lib"
cp "$TREE/build/libliggghts.so" "$stage/lib/"
cp "$TREE/build.log" "$stage/"
{
    echo "key $KEY"
    echo "$KEY_LINES"
    echo "built $(date -u +%Y-%m-%dT%H:%M:%SZ) on $(uname -m), $(nproc) cores, $JOBS jobs"
    echo "$(g++ --version | head -n 1); $(cmake --version | head -n 1)"
    echo "download_seconds $DOWNLOAD_SECONDS"
    echo "build_seconds $BUILD_SECONDS (wall; incremental if $TREE had objects)"
    echo "library_bytes $(stat -c %s "$stage/lib/libliggghts.so")"
} >"$stage/build-info.txt"
touch "$stage/complete"
rm -rf "$OUT"
mv "$stage" "$OUT"
say "built $LIBRARY ($(stat -c %s "$LIBRARY") bytes) in $BUILD_SECONDS s wall"
