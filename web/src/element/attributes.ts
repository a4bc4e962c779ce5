// <skeg-viewer>'s attributes reflected as properties, the convention of built-in elements and
// model-viewer: `el.mode = 'interactive'` sets mode="interactive", `el.mode` reads it back. One
// table says each attribute's property, kind and default; installAttributeProperties puts the
// accessors on the element's prototype (an accessor the class defines itself wins).

import type { ViewerMode } from '../viewer/settings.js';

/** The properties that mirror attributes (README, "Embedding", has the table). */
export interface ReflectedProperties {
  /** `character`: a built-in name (`penguin`, `barbapapa`, `noseguy`) or a character file's URL. */
  characterName: string;
  /** `src`: a character file or rigged glTF by URL ('' when absent); wins over `character`. */
  src: string;
  /** `mode`: 'walk' (also for a missing or unknown value), 'interactive' or 'build'. */
  mode: ViewerMode;
  /** `resolution`: cells along the body's longest side; null when absent (the file's cell size). */
  resolution: number | null;
  /** `auto-walk`: walks continuously. */
  autoWalk: boolean;
  /** `autoplay`: the same as `auto-walk` (model-viewer's name). */
  autoplay: boolean;
  /** `controls`: orbit, drag and keys (true unless `controls="off"`). */
  controls: boolean;
  /** `background`: a CSS colour ('' when absent: `--skeg-background`, else the default). */
  background: string;
  /** `alt`: the accessible name ('' when absent). */
  alt: string;
  /** `toolbar`: 'on' / 'off' ('' when absent: shown on touch screens). */
  toolbar: string;
  /** `touch-action`: 'pan-y' (default: vertical swipes scroll the page), 'pan-x' or 'none'. */
  touchAction: 'pan-y' | 'pan-x' | 'none';
  /** `motion`: 'auto' (default: the system's prefers-reduced-motion), 'reduce' or 'full'. */
  motion: 'auto' | 'reduce' | 'full';
  /** `loading`: 'lazy' (also for a missing or unknown value: start near the viewport) or 'eager'. */
  loading: 'lazy' | 'eager';
  /** `poster`: an image URL shown until the viewer has loaded ('' when absent: the name placeholder). */
  poster: string;
}

type Spec =
  | { attribute: string; kind: 'string'; fallback: string }
  | { attribute: string; kind: 'enum'; values: readonly string[]; fallback: string }
  | { attribute: string; kind: 'flag'; fallback: boolean }
  | { attribute: string; kind: 'integer' };

const SPECS: { readonly [P in keyof ReflectedProperties]: Spec } = {
  characterName: { attribute: 'character', kind: 'string', fallback: 'penguin' },
  src: { attribute: 'src', kind: 'string', fallback: '' },
  mode: { attribute: 'mode', kind: 'enum', values: ['walk', 'interactive', 'build'], fallback: 'walk' },
  resolution: { attribute: 'resolution', kind: 'integer' },
  autoWalk: { attribute: 'auto-walk', kind: 'flag', fallback: false },
  autoplay: { attribute: 'autoplay', kind: 'flag', fallback: false },
  controls: { attribute: 'controls', kind: 'flag', fallback: true },
  background: { attribute: 'background', kind: 'string', fallback: '' },
  alt: { attribute: 'alt', kind: 'string', fallback: '' },
  toolbar: { attribute: 'toolbar', kind: 'string', fallback: '' },
  touchAction: { attribute: 'touch-action', kind: 'enum', values: ['pan-y', 'pan-x', 'none'], fallback: 'pan-y' },
  motion: { attribute: 'motion', kind: 'enum', values: ['auto', 'reduce', 'full'], fallback: 'auto' },
  loading: { attribute: 'loading', kind: 'enum', values: ['lazy', 'eager'], fallback: 'lazy' },
  poster: { attribute: 'poster', kind: 'string', fallback: '' },
};

/** Attribute name → property name, for every reflected attribute. */
export const REFLECTED_ATTRIBUTES: ReadonlyMap<string, keyof ReflectedProperties> = new Map(
  (Object.keys(SPECS) as (keyof ReflectedProperties)[]).map((property) => [SPECS[property].attribute, property]),
);

const FALSE_WORDS = new Set(['false', 'off', '0', 'no']);

/** A boolean attribute's value: `absent` when missing, false for false/off/0/no, else true. */
export function boolAttr(value: string | null, absent: boolean): boolean {
  return value === null ? absent : !FALSE_WORDS.has(value.trim().toLowerCase());
}

function read(spec: Spec, value: string | null): unknown {
  switch (spec.kind) {
    case 'string':
      return value ?? spec.fallback;
    case 'enum':
      return value !== null && spec.values.includes(value.trim().toLowerCase()) ? value.trim().toLowerCase() : spec.fallback;
    case 'flag':
      return boolAttr(value, spec.fallback);
    case 'integer': {
      const n = value === null || value.trim() === '' ? NaN : Number(value);
      return Number.isFinite(n) ? n : null;
    }
  }
}

function write(spec: Spec, el: Element, value: unknown): void {
  if (spec.kind === 'flag') {
    // A flag that is on by default is written out ("on"/"off"); one that is off is present or not.
    if (spec.fallback) el.setAttribute(spec.attribute, value ? 'on' : 'off');
    else if (value) el.setAttribute(spec.attribute, '');
    else el.removeAttribute(spec.attribute);
  } else if (value === null || value === undefined) {
    el.removeAttribute(spec.attribute);
  } else {
    el.setAttribute(spec.attribute, String(value));
  }
}

/** Defines the reflected properties on `proto`, except those it already has. */
export function installAttributeProperties(proto: object): void {
  for (const property of Object.keys(SPECS) as (keyof ReflectedProperties)[]) {
    if (Object.prototype.hasOwnProperty.call(proto, property)) continue;
    const spec = SPECS[property];
    Object.defineProperty(proto, property, {
      configurable: true,
      enumerable: true,
      get(this: Element) {
        return read(spec, this.getAttribute(spec.attribute));
      },
      set(this: Element, value: unknown) {
        write(spec, this, value);
      },
    });
  }
}

/**
 * Moves properties set on `el` before its class was defined (own properties shadowing the
 * accessors) onto the accessors, so they reach the attributes. Call when connected.
 */
export function upgradeProperties(el: object): void {
  const own = el as Record<string, unknown>;
  for (const property of Object.keys(SPECS)) {
    if (!Object.prototype.hasOwnProperty.call(el, property)) continue;
    const value = own[property];
    delete own[property];
    own[property] = value;
  }
}
