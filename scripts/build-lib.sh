#!/usr/bin/env bash
# The library build (npm run build:lib): ES modules + WASM in dist-lib/ (see vite.lib.config.ts)
# and TypeScript declarations in dist-lib/types/.
set -euo pipefail
cd "$(dirname "$0")/.."
SKEG_LIB=module npx vite build -c vite.lib.config.ts --logLevel warn
SKEG_LIB=standalone npx vite build -c vite.lib.config.ts --logLevel warn
SKEG_LIB=inline npx vite build -c vite.lib.config.ts --logLevel warn
# The `skeg` command line (bin/skeg.js), for Node.
npx vite build -c vite.cli.config.ts --logLevel warn
rm -rf dist-lib/types
npx tsc -p tsconfig.lib.json
# The declarations import the wasm-bindgen types by their repository path. Those use
# Symbol.dispose: name its lib, so an app compiling with lib ES2023 and skipLibCheck off still
# type-checks them.
mkdir -p dist-lib/types/rust/pkg
{ echo '/// <reference lib="esnext.disposable" />'; cat rust/pkg/skeg.d.ts; } > dist-lib/types/rust/pkg/skeg.d.ts
echo "[build:lib] dist-lib/: $(cd dist-lib && ls -1 *.js *.wasm standalone/*.js inline/*.js cli/*.js | tr '\n' ' ')"
