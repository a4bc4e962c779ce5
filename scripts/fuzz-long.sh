#!/usr/bin/env bash
# The long fuzz run: the parser properties of rust/tests/fuzz_parsers.rs with many more cases
# (default 20 000 per property; `scripts/fuzz-long.sh 100000` for more), then the URL-parser
# property test with as many random strings. Failing cases are shrunk and saved to
# rust/tests/fuzz_parsers.proptest-regressions (commit it: `cargo test` replays it first).
set -euo pipefail
cd "$(dirname "$0")/.."
CASES="${1:-20000}"
echo "fuzz: $CASES cases per property"
PROPTEST_CASES="$CASES" cargo test --manifest-path rust/Cargo.toml --test fuzz_parsers -- --nocapture 2>&1 | grep -E '^fuzz|^test |test result|panicked|minimal failing'
SKEG_FUZZ_CASES="$CASES" npx vitest run --project unit tests/unit/url-state.test.ts
