// Settings and mode in the URL (shareable links): parsed defensively, every value checked,
// unknown or bad values ignored with a note rather than breaking the page.

import { CHARACTER_NAMES } from '../characters.js';
import { DEFAULT_SETTINGS, type ViewerSettings } from '../viewer/settings.js';

export interface UrlState {
  character: string;
  /** `?src=…`: a character file or rigged glTF (.json, .glb, .gltf) to load instead of a built-in. */
  src?: string;
  settings: ViewerSettings;
  /** Human-readable notes about values that were ignored. */
  ignored: string[];
}

const KERNELS = ['file', 'polynomial', 'inverseSquare', 'three'] as const;

function number(v: string, lo: number, hi: number): number | undefined {
  if (!/^-?\d+(\.\d+)?([eE]-?\d+)?$/.test(v.trim())) return undefined;
  const n = Number(v);
  // + 0 turns "-0" into 0, so that a parsed state equals its formatted-and-reparsed self.
  return Number.isFinite(n) && n >= lo && n <= hi ? n + 0 : undefined;
}

function flag(v: string): boolean | undefined {
  return v === '1' || v === 'true' ? true : v === '0' || v === 'false' ? false : undefined;
}

/** Reads `?character=…&src=…&mode=…&cell=…` etc.; anything invalid falls back to the default. */
export function parseUrlState(search: string): UrlState {
  const params = new URLSearchParams(search.length > 4096 ? '' : search);
  const settings: ViewerSettings = { ...DEFAULT_SETTINGS };
  const ignored: string[] = [];
  let character: string = CHARACTER_NAMES[0];
  const take = <T>(key: string, parse: (v: string) => T | undefined, set: (v: T) => void) => {
    const raw = params.get(key);
    if (raw === null) return;
    const v = parse(raw);
    if (v === undefined) ignored.push(`${key}=${raw.slice(0, 40)}`);
    else set(v);
  };
  take('character', (v) => ((CHARACTER_NAMES as readonly string[]).includes(v) ? v : undefined), (v) => (character = v));
  let src: string | undefined;
  take('src', (v) => (v.length <= 2048 && /\.(json|glb|gltf)([?#].*)?$/i.test(v) ? v : undefined), (v) => (src = v));
  take('mode', (v) => (v === 'walk' || v === 'interactive' || v === 'build' ? v : undefined), (v) => (settings.mode = v));
  take('cell', (v) => number(v, 0, 0.2), (v) => (settings.cellSize = v));
  take('iso', (v) => number(v, 0.05, 0.95), (v) => (settings.iso = v));
  take('kernel', (v) => ((KERNELS as readonly string[]).includes(v) ? (v as ViewerSettings['kernel']) : undefined), (v) => (settings.kernel = v));
  take('skeleton', flag, (v) => (settings.showSkeleton = v));
  take('body', flag, (v) => (settings.showBody = v));
  take('wire', flag, (v) => (settings.wireframe = v));
  take('steps', (v) => number(v, 1, 50), (v) => (settings.solverSteps = Math.round(v)));
  take('damping', (v) => number(v, 0, 5), (v) => (settings.damping = v));
  take('follow', flag, (v) => (settings.follow = v));
  return { character, ...(src === undefined ? {} : { src }), settings, ignored };
}

/** The query string for a state: only values that differ from the defaults. */
export function formatUrlState(character: string, s: ViewerSettings): string {
  const params = new URLSearchParams();
  const d = DEFAULT_SETTINGS;
  if (character !== CHARACTER_NAMES[0]) params.set('character', character);
  if (s.mode !== d.mode) params.set('mode', s.mode);
  if (s.cellSize !== d.cellSize) params.set('cell', String(s.cellSize));
  if (s.iso !== d.iso) params.set('iso', String(s.iso));
  if (s.kernel !== d.kernel) params.set('kernel', s.kernel);
  if (s.showSkeleton !== d.showSkeleton) params.set('skeleton', s.showSkeleton ? '1' : '0');
  if (s.showBody !== d.showBody) params.set('body', s.showBody ? '1' : '0');
  if (s.wireframe !== d.wireframe) params.set('wire', s.wireframe ? '1' : '0');
  if (s.solverSteps !== d.solverSteps) params.set('steps', String(s.solverSteps));
  if (s.damping !== d.damping) params.set('damping', String(s.damping));
  if (s.follow !== d.follow) params.set('follow', s.follow ? '1' : '0');
  const q = params.toString();
  return q ? `?${q}` : '';
}
