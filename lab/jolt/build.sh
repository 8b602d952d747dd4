#!/usr/bin/env bash
# Builds Jolt Physics' JS bindings (JoltPhysics.js) as ONE single-thread WASM module with fixed-width
# WASM SIMD (-msimd128, Jolt's SSE4.2 paths lowered to WASM SIMD by emscripten) and Jolt's
# JPH_CROSS_PLATFORM_DETERMINISTIC, the wasm inlined (-sSINGLE_FILE) so Node, browsers and workers
# load it without fetching a .wasm file. No npm build of jolt-physics has this combination: the
# only SIMD one is multithreaded (SharedArrayBuffer, a 16-thread pool at load) and none sets the
# deterministic option.
#
# It does not use JoltPhysics.js's CMakeLists.txt as is: that one downloads Jolt at configure time
# (FetchContent), expects an emsdk tree and runs the closure compiler. Instead it compiles the
# pinned Jolt sources with Jolt's own Build/CMakeLists.txt (the Jolt library target only), runs
# emscripten's WebIDL binder on JoltJS.idl, and links with the same settings as JoltPhysics.js's
# wasm-compat build, minus closure, plus the determinism and SIMD flags (all listed below and in
# the build record).
#
# Network, only for what is missing (each step is skipped when its result is there):
#   - Debian's package registry: `apt-get install -y emscripten` (3.1.6 on Debian 12);
#   - Debian's registry: python3-ply (emscripten's WebIDL binder needs it, the package does not
#     depend on it);
#   - the npm registry: `acorn` (emscripten's JS optimiser needs it; installed under $WORK/tools,
#     outside the repo and its package.json);
#   - the sources: bare git copies of jrouwe/JoltPhysics.js and jrouwe/JoltPhysics, given by
#     JOLT_JS_GIT and JOLT_GIT (git directories holding the pinned commits; this script never
#     clones). Everything after that is offline.
#
# Every compile runs under `nice -n 19` with at most JOBS=2 jobs: the machine's two cores are
# shared with evolution runs.
#
# The Jolt engine family this build was made for was measured and not kept (docs/lab/jolt.md);
# its code is at commit 04b2c01 (src/sim/jolt/, vendor/jolt/, which this
# script reproduces byte for byte). Kept to make the build again for a next measurement.
#
# Usage: bash lab/jolt/build.sh [out-dir]   (default vendor/jolt)
#   env: WORK (default /tmp/jolt-build), JOBS (default 2), JOLT_JS_GIT, JOLT_GIT, INITIAL_MEMORY
#   (bytes, default 32 MB).
set -euo pipefail

# The pinned sources. JoltPhysics.js v1.0.1 is the newest release whose pinned Jolt (GIT_TAG
# v5.5.0 in its CMakeLists.txt) was in the stored copy of jrouwe/JoltPhysics; v1.1.0 pins Jolt
# v5.6.0, which that copy does not hold.
JOLT_JS_COMMIT=ff70b0cbc3523c3c16d8a465ece4eeff666dc4bc   # JoltPhysics.js "Bump to 1.0.1"
JOLT_COMMIT=23dadd0e603f1b321142d4c74df07fce85064989      # JoltPhysics v5.5.0
JOLT_JS_VERSION=1.0.1
JOLT_VERSION=5.5.0

REPO=$(cd "$(dirname "$0")/../.." && pwd)
OUT=$(mkdir -p "${1:-$REPO/vendor/jolt}" && cd "${1:-$REPO/vendor/jolt}" && pwd)
WORK=${WORK:-/tmp/jolt-build}
JOBS=${JOBS:-2}
JOLT_JS_GIT=${JOLT_JS_GIT:-/work/.mirror/jrouwe+JoltPhysics.js/repo}
JOLT_GIT=${JOLT_GIT:-/work/.mirror/jrouwe+JoltPhysics/repo}
NAME=jolt-physics.simd-det.wasm-compat
NICE="nice -n 19"

step() { echo "== $*" >&2; }
fail() { echo "lab/jolt/build.sh: $*" >&2; exit 1; }

# 1. Toolchain (network: Debian's registry, npm registry).
if ! command -v emcc >/dev/null; then
  step "installing Debian's emscripten (network: Debian packages)"
  apt-get install -y emscripten >/dev/null || fail "apt-get install -y emscripten failed (run apt-get update first?)"
fi
# Debian's emscripten leaves out the WebIDL binder's parser generator (ply). Debian's own python runs
# the binder: a python3 earlier on PATH (pyenv, a venv) would not see python3-ply.
if ! /usr/bin/python3 -c 'import ply' 2>/dev/null; then
  step "installing python3-ply for the WebIDL binder (network: Debian packages)"
  apt-get install -y python3-ply >/dev/null || fail "apt-get install -y python3-ply failed"
fi
EMSCRIPTEN_ROOT=${EMSCRIPTEN_ROOT:-$(dirname "$(readlink -f "$(command -v emcc)")")}
[ -f "$EMSCRIPTEN_ROOT/tools/webidl_binder.py" ] || EMSCRIPTEN_ROOT=/usr/share/emscripten
[ -f "$EMSCRIPTEN_ROOT/tools/webidl_binder.py" ] || fail "emscripten's tools/webidl_binder.py not found (set EMSCRIPTEN_ROOT)"
EMCC_VERSION=$(emcc --version | head -1)
mkdir -p "$WORK/tools"
if [ ! -f "$WORK/tools/node_modules/acorn/package.json" ]; then
  step "installing acorn for emscripten's JS optimiser (network: npm registry)"
  npm install --no-save --no-package-lock --prefix "$WORK/tools" acorn@8 >/dev/null
fi
export NODE_PATH="$WORK/tools/node_modules"
ACORN_VERSION=$(node -p "require('$WORK/tools/node_modules/acorn/package.json').version")

# 2. Sources, from the git copies (offline once they are there).
SRC="$WORK/src"
extract() { # git-dir commit dest [paths...]
  local git=$1 commit=$2 dest=$3; shift 3
  if [ -f "$dest/.commit" ] && [ "$(cat "$dest/.commit")" = "$commit" ]; then return; fi
  git --git-dir="$git" cat-file -e "$commit^{commit}" 2>/dev/null || fail "commit $commit is not in $git (bring the repository's copy first)"
  rm -rf "$dest" && mkdir -p "$dest"
  # (A stored copy may lack large files outside the paths asked for; git archive then prints an
  # "invalid object" line for them and still writes the rest, which the count below checks.)
  git --git-dir="$git" archive "$commit" "$@" 2>/dev/null | tar -x -C "$dest"
  local want have
  want=$(git --git-dir="$git" ls-tree -r --name-only "$commit" "$@" | wc -l)
  have=$(cd "$dest" && find . -type f | wc -l)
  [ "$want" = "$have" ] || fail "extracted $have of $want files of $commit from $git"
  echo "$commit" > "$dest/.commit"
}
step "sources: JoltPhysics.js $JOLT_JS_COMMIT, JoltPhysics $JOLT_COMMIT"
extract "$JOLT_JS_GIT" "$JOLT_JS_COMMIT" "$SRC/JoltPhysics.js"
# Jolt's library and build files only: the repository's assets are large files the copy may lack.
extract "$JOLT_GIT" "$JOLT_COMMIT" "$SRC/JoltPhysics" Jolt Build LICENSE
grep -q 'GIT_TAG "v'"$JOLT_VERSION"'"' "$SRC/JoltPhysics.js/CMakeLists.txt" \
  || fail "JoltPhysics.js $JOLT_JS_COMMIT does not pin Jolt v$JOLT_VERSION"

# 3. The flags. Compile: Jolt's Build/CMakeLists.txt for Distribution adds -O3, -ffp-model=precise
# and (cross-platform deterministic) -ffp-contract=off, no FMA; USE_WASM_SIMD adds -msimd128
# -msse4.2. The JoltPhysics.js settings: no custom allocator, no ObjectStream, 32-bit object
# layers, no RTTI or exceptions, no floating-point exception checks, no LTO.
JOLT_CMAKE_FLAGS=(
  -DCMAKE_BUILD_TYPE=Distribution
  -DCROSS_PLATFORM_DETERMINISTIC=ON
  -DUSE_WASM_SIMD=ON
  -DDOUBLE_PRECISION=OFF
  -DDISABLE_CUSTOM_ALLOCATOR=ON
  -DENABLE_OBJECT_STREAM=OFF
  -DOBJECT_LAYER_BITS=32
  -DFLOATING_POINT_EXCEPTIONS_ENABLED=OFF
  -DINTERPROCEDURAL_OPTIMIZATION=OFF
  -DGENERATE_DEBUG_SYMBOLS=OFF
  -DENABLE_ALL_WARNINGS=OFF
  -DENABLE_INSTALL=OFF
  -DTARGET_UNIT_TESTS=OFF -DTARGET_HELLO_WORLD=OFF -DTARGET_PERFORMANCE_TEST=OFF
  -DTARGET_SAMPLES=OFF -DTARGET_VIEWER=OFF
)
# The bindings' glue must see the same configuration defines as the library it calls.
GLUE_FLAGS=(
  -c -std=c++17 -O3 -fno-rtti -fno-exceptions -ffp-model=precise -ffp-contract=off
  -msimd128 -msse4.2
  -DNDEBUG -DJPH_CROSS_PLATFORM_DETERMINISTIC -DJPH_OBJECT_LAYER_BITS=32 -DJPH_DISABLE_CUSTOM_ALLOCATOR
  # JoltJS.h's memory read-out uses EM_ASM_PTR (emscripten 3.1.14+); on wasm32 it is EM_ASM_INT.
  -DEM_ASM_PTR=EM_ASM_INT
  -I"$SRC/JoltPhysics" -include "$SRC/JoltPhysics.js/JoltJS.h"
)
# The wasm heap, fixed (no growth): one ragdoll world uses under 12 MB of it, 10 MB of that
# Jolt's temporary allocator (JoltJS.h's default), so 32 MB rather than JoltPhysics.js's 128 MB:
# every page worker and farm process holds one instance.
INITIAL_MEMORY=${INITIAL_MEMORY:-33554432}
# Link: JoltPhysics.js's wasm-compat settings without closure (emscripten 3.1.6 names the stack
# size TOTAL_STACK), for web and worker only: 3.1.6's Node branch of an ES module calls require()
# and __dirname, which an ES module does not have, and installs process-wide uncaughtException
# handlers. Without it Node runs the web path, which decodes the inlined wasm itself.
LINK_FLAGS=(
  -O3 -fno-rtti -fno-exceptions -msimd128
  --extern-pre-js "$SRC/JoltPhysics.js/front-matter.js"
  --post-js glue.js --post-js "$SRC/JoltPhysics.js/helpers.js"
  -sALLOW_TABLE_GROWTH=1 -sWASM_BIGINT=0 -sENVIRONMENT=web,worker
  -sEXPORT_ES6=1 -sEXPORT_NAME=Jolt -sMODULARIZE=1 -sNO_EXIT_RUNTIME=1 -sNO_FILESYSTEM=1
  -sTOTAL_STACK=1048576 -sINITIAL_MEMORY="$INITIAL_MEMORY"
  -sBINARYEN_IGNORE_IMPLICIT_TRAPS=1 -sWASM=1 -sSINGLE_FILE=1
)

# 4. The Jolt library.
B="$WORK/build"
mkdir -p "$B/jolt"
if [ ! -f "$B/jolt/libJolt.a" ]; then
  step "configuring Jolt"
  (cd "$B/jolt" && emcmake cmake "$SRC/JoltPhysics/Build" "${JOLT_CMAKE_FLAGS[@]}" >cmake.log 2>&1) \
    || { tail -30 "$B/jolt/cmake.log" >&2; fail "configuring Jolt failed (log: $B/jolt/cmake.log)"; }
  step "compiling Jolt (nice -n 19, -j$JOBS)"
  $NICE cmake --build "$B/jolt" --target Jolt -j"$JOBS" >"$B/jolt/build.log" 2>&1 \
    || { grep -m5 -B2 -A8 'error' "$B/jolt/build.log" >&2; fail "compiling Jolt failed (log: $B/jolt/build.log)"; }
fi

# 5. The bindings: WebIDL -> glue.cpp + glue.js, then the glue's object file.
mkdir -p "$B/glue"
cd "$B/glue"
if [ ! -f glue.o ]; then
  step "generating and compiling the bindings"
  # emscripten 3.1.6's binder predates two things JoltJS.idl uses:
  # - [BindTo="..."] (a JS name for a C++ overload): those 20 lines are left out (AABox,
  #   OrientedBox, Mat44 and compound-shape overloads and CharacterVirtual::HasCollidedWith
  #   variants, none of which a ragdoll needs); the other overload of each name stays;
  # - binary operators (Operator="*", "+", "-"): a copy of the binder renders them as the later
  #   binders do, the same expression as its compound operators ("*=").
  grep -v 'BindTo=' "$SRC/JoltPhysics.js/JoltJS.idl" > jolt.idl
  python3 - "$EMSCRIPTEN_ROOT/tools/webidl_binder.py" "$WORK/tools/webidl_binder.py" <<'PY'
import sys
src = open(sys.argv[1]).read()
root = "__rootdir__ = os.path.dirname(__scriptdir__)"
ops = "      else:\n        raise Exception('unfamiliar operator ' + operator)"
assert root in src and ops in src, 'webidl_binder.py is not the one this patch was written for'
src = src.replace(root, "__rootdir__ = os.environ['EMSCRIPTEN_ROOT']")
src = src.replace(ops, "      else:\n        call = '(*%s %s %s%s)' % (cast_self, operator, maybe_deref, args[0])")
open(sys.argv[2], 'w').write(src)
PY
  EMSCRIPTEN_ROOT="$EMSCRIPTEN_ROOT" /usr/bin/python3 "$WORK/tools/webidl_binder.py" jolt.idl glue >binder.log 2>&1 \
    || { tail -20 binder.log >&2; fail "the WebIDL binder failed on JoltJS.idl (log: $B/glue/binder.log)"; }
  # As JoltPhysics.js does for its single-thread builds: the glue's thread_local scratch values
  # are not needed without threads.
  sed -i -e 's:thread_local::g' glue.cpp
  $NICE em++ glue.cpp "${GLUE_FLAGS[@]}" -o glue.o >glue.log 2>&1 \
    || { grep -m5 -A8 'error' glue.log >&2; fail "compiling the bindings failed (log: $B/glue/glue.log)"; }
fi

# 6. Link into one ES module with the wasm inlined.
step "linking $NAME.js"
$NICE em++ glue.o "$B/jolt/libJolt.a" "${LINK_FLAGS[@]}" -o "$NAME.js" >link.log 2>&1 \
  || { tail -20 link.log >&2; fail "linking failed (log: $B/glue/link.log)"; }
# JoltPhysics.js's workaround for an emscripten bug with dynamic import in its glue.
sed -i -e 's:replace_by_import:import:g' "$NAME.js"

cp "$NAME.js" "$OUT/$NAME.js"
SHA=$(sha256sum "$OUT/$NAME.js" | cut -d' ' -f1)
BYTES=$(stat -c %s "$OUT/$NAME.js")
# The build record: what went in, with which flags, and what came out.
{
  echo "{"
  echo "  \"artefact\": \"$NAME.js\","
  echo "  \"sha256\": \"$SHA\","
  echo "  \"bytes\": $BYTES,"
  echo "  \"joltPhysicsJs\": { \"version\": \"$JOLT_JS_VERSION\", \"commit\": \"$JOLT_JS_COMMIT\" },"
  echo "  \"joltPhysics\": { \"version\": \"$JOLT_VERSION\", \"commit\": \"$JOLT_COMMIT\" },"
  echo "  \"emcc\": \"$EMCC_VERSION\","
  echo "  \"acorn\": \"$ACORN_VERSION\","
  printf '  "joltCmake": ['; printf '"%s", ' "${JOLT_CMAKE_FLAGS[@]}" | sed 's/, $//'; echo '],'
  printf '  "glue": ['; printf '"%s", ' "${GLUE_FLAGS[@]}" | sed "s#$SRC#<src>#g; s/, \$//"; echo '],'
  printf '  "link": ['; printf '"%s", ' "${LINK_FLAGS[@]}" | sed "s#$SRC#<src>#g; s/, \$//"; echo ']'
  echo "}"
} > "$OUT/build.json"
step "built $OUT/$NAME.js ($BYTES bytes, sha256 $SHA)"
