# The nightly toolchain of the threaded build (sourced by setup.sh and build-threads.sh).
# Pinned: the `nightly` this machine's image carries is rustc 1.97.0-nightly (e50aa6fba
# 2026-05-19), the channel's nightly-2026-05-20. It is used when present under either name;
# setup.sh installs nightly-2026-05-20 otherwise.
NIGHTLY_PINNED=nightly-2026-05-20
NIGHTLY_RUSTC="rustc 1.97.0-nightly (e50aa6fba 2026-05-19)"

# Sets NIGHTLY to an installed toolchain of the pinned version, if any.
nightly_find() {
  NIGHTLY=""
  local installed
  installed=$(rustup toolchain list 2>/dev/null || true)
  for t in "$NIGHTLY_PINNED" nightly; do
    # Listed first: `rustup run` of a toolchain that is not installed is slow to fail.
    grep -q "^$t-" <<<"$installed" || continue
    if [ "$(rustup run "$t" rustc -V 2>/dev/null)" = "$NIGHTLY_RUSTC" ]; then
      NIGHTLY=$t
      return 0
    fi
  done
  return 1
}

# True when the pinned nightly, its rust-src and its wasm32 target are installed; else
# NIGHTLY_MISSING says what is missing.
nightly_ready() {
  if ! nightly_find; then
    NIGHTLY_MISSING="no $NIGHTLY_PINNED toolchain ($NIGHTLY_RUSTC); run npm run setup"
    return 1
  fi
  local sysroot
  sysroot=$(rustup run "$NIGHTLY" rustc --print sysroot)
  if [ ! -d "$sysroot/lib/rustlib/src/rust/library" ]; then
    NIGHTLY_MISSING="$NIGHTLY has no rust-src component; run npm run setup"
    return 1
  fi
  if [ ! -d "$sysroot/lib/rustlib/wasm32-unknown-unknown" ]; then
    NIGHTLY_MISSING="$NIGHTLY has no wasm32-unknown-unknown target; run npm run setup"
    return 1
  fi
  return 0
}
