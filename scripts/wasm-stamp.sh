# Stamps of the WASM builds (sourced by build-wasm.sh and build-threads.sh), so that a build
# whose inputs have not changed is skipped: wasm-bindgen and wasm-opt take ~8 s even when
# cargo has nothing to do. A build's stamp, `.skeg-stamp` in its output folder, holds
#   line 1: a hash of its inputs: rust/src/**, rust/Cargo.toml, rust/Cargo.lock,
#           rust/.cargo/config.toml, the build scripts, the environment that changes the
#           compile (RUSTFLAGS, CARGO_PROFILE_* …), and what the caller adds (command line,
#           flags, tool versions);
#   line 2: a hash of the files it wrote, so a folder changed or half-written by anything
#           else (a plain wasm-pack run, a build stopped midway) is rebuilt.
# No stamp (a clean clone) always builds. Run from the repository root.

STAMP_NAME=.skeg-stamp

# The version line of a tool on PATH, or "none".
tool_version() {
  local path
  path=$(command -v "$1") || { echo "$1: none"; return 0; }
  path=$(readlink -f "$path")
  case $path in
    # The npm package binaryen's tools are 10 MB scripts that take ~0.6 s to start: the
    # package's version names them.
    */node_modules/binaryen/bin/*) echo "$1: npm binaryen $(grep -m 1 '"version"' "${path%/bin/*}/package.json")" ;;
    *) "$1" --version 2>&1 | head -n 1 ;;
  esac
}

# A hash of the crate's sources and config, the build scripts, the compile environment and
# the arguments (one string each).
wasm_inputs() {
  {
    (cd rust && find src -type f -print0 | LC_ALL=C sort -z | xargs -0 sha256sum)
    for f in rust/Cargo.toml rust/Cargo.lock rust/.cargo/config.toml scripts/wasm-stamp.sh scripts/build-wasm.sh scripts/build-threads.sh; do
      if [ -f "$f" ]; then sha256sum "$f"; else echo "absent $f"; fi
    done
    env | LC_ALL=C grep -E '^(RUSTFLAGS|RUSTUP_TOOLCHAIN|CARGO_ENCODED_RUSTFLAGS|CARGO_BUILD_[A-Z_]+|CARGO_PROFILE_[A-Z_]+|CARGO_TARGET_WASM32_[A-Z_]+)=' | LC_ALL=C sort
    printf '%s\n' "$@"
  } | sha256sum | cut -c1-64
}

# A hash of the files in the output folder $1 (its stamp aside); empty when it has no
# skeg_bg.wasm or skeg.js.
wasm_outputs() {
  [ -f "$1/skeg_bg.wasm" ] && [ -f "$1/skeg.js" ] || return 0
  (cd "$1" && find . -type f ! -name "$STAMP_NAME" -print0 | LC_ALL=C sort -z | xargs -0 sha256sum) | sha256sum | cut -c1-64
}

# Why the build in folder $1 with inputs hash $2 must run ("no stamp", …), or nothing when
# it is up to date.
wasm_stale() {
  local stamp="$1/$STAMP_NAME"
  if [ ! -f "$stamp" ]; then echo "no stamp"; return; fi
  if [ "$(sed -n 1p "$stamp")" != "$2" ]; then echo "sources, flags or tools changed"; return; fi
  local out
  out=$(wasm_outputs "$1")
  if [ -z "$out" ]; then echo "output files missing"; return; fi
  if [ "$(sed -n 2p "$stamp")" != "$out" ]; then echo "output files changed since the last build"; fi
}

# True, after "[$1] up to date ($2)", when the build into folder $2 with inputs hash $3 can
# be skipped (SKEG_WASM_FORCE=1: never). Otherwise prints "[$1] building $2 (why)", then $4,
# and removes the stamp, so that a build that fails leaves none.
wasm_skip() {
  local why
  why=$(wasm_stale "$2" "$3")
  if [ "${SKEG_WASM_FORCE:-}" = 1 ]; then why="SKEG_WASM_FORCE=1"; fi
  if [ -z "$why" ]; then
    echo "[$1] up to date ($2)"
    return 0
  fi
  echo "[$1] building $2 ($why)${4:+: $4}"
  WASM_BUILD_START=$(date +%s)
  rm -f "$2/$STAMP_NAME"
  return 1
}

# After a successful build into folder $2 with inputs hash $3: writes its stamp and says so.
wasm_built() {
  printf '%s\n%s\n' "$3" "$(wasm_outputs "$2")" >"$2/$STAMP_NAME"
  echo "[$1] built $2 in $(($(date +%s) - WASM_BUILD_START)) s ($(wc -c <"$2/skeg_bg.wasm") bytes)"
}
