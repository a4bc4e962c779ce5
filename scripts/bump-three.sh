#!/usr/bin/env bash
# Moves the newest three.js the package is tested with (the dev dependencies three-newest,
# three and @types/three) to the registry's latest, so that tests/e2e/package.test.ts, which
# reads only the pinned versions, tests it from then on. Run by hand (it asks the registry);
# the tests never do. The oldest (three-oldest) stays at the peer range's lowest version.
set -euo pipefail
cd "$(dirname "$0")/.."

latest=$(npm view three version)
pinned=$(node -p "require('./package.json').devDependencies['three-newest'].replace('npm:three@', '')")
if [ "$latest" = "$pinned" ]; then
  echo "[bump-three] three-newest is $pinned, the registry's latest: nothing to do"
  exit 0
fi
types=three@$latest
if npm view "@types/three@$latest" version >/dev/null 2>&1; then
  npm install --no-audit --no-fund -D --save-exact "three-newest@npm:three@$latest" "three@$latest" "@types/three@$latest"
else
  echo "[bump-three] warning: @types/three@$latest is not published yet; @types/three stays"
  npm install --no-audit --no-fund -D --save-exact "three-newest@npm:three@$latest" "$types"
fi
echo "[bump-three] three-newest: $pinned -> $latest; run npm test (tests/e2e/package.test.ts) and commit package.json and package-lock.json"
