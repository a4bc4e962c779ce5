// Property test of the URL parser (web/src/ui/url-state.ts) with random query strings from a
// seeded generator: it never throws, every setting it returns is in range, ignored notes stay
// short, and format → parse is the identity. SKEG_FUZZ_CASES (scripts/fuzz-long.sh) runs more.
import { describe, expect, it } from 'vitest';
import { CHARACTER_NAMES, DEFAULT_SETTINGS, type ViewerSettings } from '../../web/src/viewer/viewer.js';
import { formatUrlState, parseUrlState } from '../../web/src/ui/url-state.js';
import { rng } from '../../bench/stats.js'; // seeded mulberry32: a failure names a reproducible case

const CASES = Number(process.env.SKEG_FUZZ_CASES ?? 3000);
const SEED = Number(process.env.SKEG_FUZZ_SEED ?? 0x5eed);

const KEYS = ['character', 'mode', 'cell', 'iso', 'kernel', 'skeleton', 'body', 'wire', 'steps', 'damping', 'follow', 'x', '', 'ISO', 'iso[]', '__proto__', 'constructor'];
const VALUES = [
  '', '0', '1', '-1', 'true', 'false', 'NaN', 'Infinity', '-Infinity', '1e309', '1e-400', '0.5', '0.05', '0.95', '0.950001', '.5', '5.', '0x10',
  '1e9', '50', '50.4', '50.5', '0.2', '0.2000001', '-0', ' 0.5', '0.5 ', '0.5\n', 'walk', 'interactive', 'Walk', 'penguin', 'barbapapa', 'noseguy',
  'file', 'polynomial', 'inverseSquare', 'three', '<script>', '%', '%zz', '%00', '%E2%82%AC', '%ED%A0%80', '&', '=', '==', '+', '☃', '\u0000', '\ud800',
];
const ALPHABET = [...'abc019.-+eE%&=?#/ ;:,\u00e9\u2603\ud83d\ude00\ud800\u0000\n\t"\'<>[]{}'];

/** encodeURIComponent, or the raw text for lone surrogates (which it cannot encode). */
function encode(s: string): string {
  try {
    return encodeURIComponent(s);
  } catch {
    return s;
  }
}

function pick<T>(r: () => number, list: readonly T[]): T {
  return list[Math.floor(r() * list.length)]!;
}

function randomChars(r: () => number, max: number): string {
  let s = '';
  const n = Math.floor(r() * max);
  for (let i = 0; i < n; i++) s += r() < 0.8 ? pick(r, ALPHABET) : String.fromCharCode(Math.floor(r() * 0x10000));
  return s;
}

/** A random query: known keys and hostile values, random characters, or a very long string. */
function randomQuery(r: () => number): string {
  const kind = r();
  if (kind < 0.1) return randomChars(r, 200);
  if (kind < 0.13) return `?iso=0.6&${'x'.repeat(4000 + Math.floor(r() * 200))}`;
  const parts: string[] = [];
  const n = 1 + Math.floor(r() * 8);
  for (let i = 0; i < n; i++) {
    const key = r() < 0.9 ? pick(r, KEYS) : randomChars(r, 8);
    const value = r() < 0.7 ? pick(r, VALUES) : r() < 0.5 ? String((r() - 0.5) * 10 ** Math.floor(r() * 12 - 4)) : randomChars(r, 20);
    parts.push(r() < 0.5 ? `${key}=${value}` : `${encode(key)}=${encode(value)}`);
  }
  return (r() < 0.8 ? '?' : '') + parts.join(r() < 0.9 ? '&' : ';');
}

/** What is out of range in a parsed state ('' when nothing): plain checks, fast enough for 10⁵ cases. */
function insane(s: ViewerSettings, character: string): string {
  const bad: string[] = [];
  if (!(CHARACTER_NAMES as readonly string[]).includes(character)) bad.push(`character ${character}`);
  if (s.mode !== 'walk' && s.mode !== 'interactive') bad.push(`mode ${String(s.mode)}`);
  if (!['file', 'polynomial', 'inverseSquare', 'three'].includes(s.kernel)) bad.push(`kernel ${String(s.kernel)}`);
  if (!(Object.is(s.cellSize, 0) || (s.cellSize > 0 && s.cellSize <= 0.2))) bad.push(`cellSize ${s.cellSize}`);
  if (!(s.iso >= 0.05 && s.iso <= 0.95)) bad.push(`iso ${s.iso}`);
  if (!(Number.isInteger(s.solverSteps) && s.solverSteps >= 1 && s.solverSteps <= 50)) bad.push(`solverSteps ${s.solverSteps}`);
  if (!(s.damping >= 0 && s.damping <= 5) || Object.is(s.damping, -0)) bad.push(`damping ${s.damping}`);
  for (const b of [s.showSkeleton, s.showBody, s.wireframe, s.follow, s.autoWalk]) if (typeof b !== 'boolean') bad.push(`flag ${String(b)}`);
  return bad.join(', ');
}

describe('parseUrlState on random query strings', () => {
  it(`never throws, returns settings in range, and round-trips (${CASES} cases)`, () => {
    const r = rng(SEED);
    let ignored = 0;
    let changed = 0;
    for (let k = 0; k < CASES; k++) {
      const query = randomQuery(r);
      let state: ReturnType<typeof parseUrlState>;
      try {
        state = parseUrlState(query);
      } catch (e) {
        throw new Error(`case ${k} (seed ${SEED}): parseUrlState(${JSON.stringify(query)}) threw ${String(e)}`);
      }
      const where = `case ${k} (seed ${SEED}), query ${JSON.stringify(query)}`;
      const problem = insane(state.settings, state.character);
      if (problem) expect.fail(`${where}: ${problem}`);
      if (state.ignored.some((note) => note.length > 64)) expect.fail(`${where}: a long note ${state.ignored.join(' ')}`);
      // What the app writes back into the URL reads as the same state.
      const again = parseUrlState(formatUrlState(state.character, state.settings));
      if (again.ignored.length > 0 || again.character !== state.character || JSON.stringify(again.settings) !== JSON.stringify(state.settings) || !Object.is(again.settings.cellSize, state.settings.cellSize)) {
        expect.fail(`${where}: does not round-trip: ${JSON.stringify(again)} vs ${JSON.stringify(state)}`);
      }
      ignored += state.ignored.length;
      if (JSON.stringify(state.settings) !== JSON.stringify(DEFAULT_SETTINGS)) changed++;
    }
    // The generator reaches both sides of the parser: values taken and values refused (measured
    // with the default seed: 5177 notes and 334 changed settings in 3000 cases).
    expect(ignored).toBeGreaterThan(CASES);
    expect(changed).toBeGreaterThan(CASES / 10);
  });

  it('reads every valid value it is given', () => {
    const r = rng(SEED + 1);
    for (let k = 0; k < Math.min(CASES, 1000); k++) {
      const s: ViewerSettings = {
        ...DEFAULT_SETTINGS,
        mode: pick(r, ['walk', 'interactive'] as const),
        cellSize: Math.round(r() * 2000) / 10000,
        iso: (5 + Math.round(r() * 90)) / 100,
        kernel: pick(r, ['file', 'polynomial', 'inverseSquare', 'three'] as const),
        showSkeleton: r() < 0.5,
        showBody: r() < 0.5,
        wireframe: r() < 0.5,
        solverSteps: 1 + Math.floor(r() * 50),
        damping: Math.round(r() * 500) / 100,
        follow: r() < 0.5,
      };
      const character = pick(r, CHARACTER_NAMES);
      const parsed = parseUrlState(formatUrlState(character, s));
      expect(parsed.ignored).toEqual([]);
      expect(parsed.character).toBe(character);
      expect(parsed.settings).toEqual(s);
    }
  });
});
