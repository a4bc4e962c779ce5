// Character loading: a built-in by name or a file fetched from a URL, parsed and built with the
// viewer's kernel setting. Every failure is reported through `onError` with a message a user
// can act on and thrown; nothing is replaced, so the caller keeps its last good character.

import { Character, parseCharacter, type CharacterDocument } from '../character.js';
import { BUILT_IN_CHARACTERS, isBuiltIn } from '../characters.js';
import { errorMessage, report, type ViewerCallbacks } from './callbacks.js';
import type { ViewerSettings } from './settings.js';

/** True for a URL (or name) of a rigged glTF: `.glb` or `.gltf`, before any query or fragment. */
export function isGltfUrl(nameOrUrl: string): boolean {
  return /\.(glb|gltf)([?#].*)?$/i.test(nameOrUrl);
}

/** Resolves a character URL against the page. */
export function characterUrl(url: string, base: string | URL = document.baseURI): string {
  return new URL(url, base).href;
}

/**
 * A built-in character by name (no fetch), or a character file fetched from a URL, parsed,
 * with messages a user can act on.
 */
export async function fetchCharacter(nameOrUrl: string, base?: string | URL): Promise<CharacterDocument> {
  if (isBuiltIn(nameOrUrl)) return BUILT_IN_CHARACTERS[nameOrUrl];
  let url: string;
  try {
    url = characterUrl(nameOrUrl, base);
  } catch {
    throw new Error(`'${nameOrUrl}' is neither a built-in character (${Object.keys(BUILT_IN_CHARACTERS).join(', ')}) nor a URL`);
  }
  let response: Response;
  try {
    response = await fetch(url);
  } catch (e) {
    throw new Error(`could not fetch character '${nameOrUrl}' (${url}): ${errorMessage(e)}`);
  }
  if (!response.ok) throw new Error(`could not fetch character '${nameOrUrl}': HTTP ${response.status} for ${url}`);
  const text = await response.text();
  try {
    return parseCharacter(text);
  } catch (e) {
    throw new Error(`${url}: ${errorMessage(e)}`);
  }
}

/** The seed's 1/r² kernel with the same visible radius as the polynomial one (iso ≈ 0.5). */
function withKernel(doc: CharacterDocument, kernel: ViewerSettings['kernel'], iso: number): CharacterDocument {
  if (kernel === 'file') return doc;
  const sources = doc.body.sources.map((s) => {
    const radius = s.radius ?? 1;
    if (kernel === 'inverseSquare') {
      // Polynomial: s(1 − d²/R²)³ = iso at d ≈ 0.454 R (iso 0.5). 1/d²: strength' / d² = iso.
      const visible = 0.454 * radius;
      return { ...s, kernel, strength: (s.strength ?? 1) * iso * visible * visible };
    }
    return { ...s, kernel };
  });
  return { ...doc, body: { ...doc.body, kernel: kernel === 'three' ? 'polynomial' : kernel, sources } };
}

/** Fetches and builds characters for one viewer, reporting failures through its callbacks. */
export class CharacterLoader {
  constructor(private readonly callbacks: ViewerCallbacks) {}

  /** The document of a built-in name or a URL (resolved against `base`). @throws Error (reported) */
  async fetch(nameOrUrl: string, base?: string | URL): Promise<CharacterDocument> {
    try {
      return await fetchCharacter(nameOrUrl, base);
    } catch (e) {
      this.fail(e);
    }
  }

  /** The bytes at `url` (a rigged glTF). @throws Error (reported) naming the URL */
  async fetchBytes(url: URL): Promise<ArrayBuffer> {
    try {
      let response: Response;
      try {
        response = await fetch(url);
      } catch (e) {
        throw new Error(`could not fetch '${url.href}': ${errorMessage(e)}`);
      }
      if (!response.ok) throw new Error(`could not fetch '${url.href}': HTTP ${response.status}`);
      return await response.arrayBuffer();
    } catch (e) {
      this.fail(e);
    }
  }

  /**
   * A new character from `input` (object or JSON text) with `settings`' kernel; its `document`
   * is the file as given (not the kernel-converted one), for later rebuilds.
   * @throws Error (reported) when the file is invalid
   */
  build(input: CharacterDocument | string, settings: Pick<ViewerSettings, 'kernel' | 'iso'>): Character {
    try {
      const doc = parseCharacter(input);
      const character = Character.fromJSON(withKernel(doc, settings.kernel, settings.iso));
      (character as { document: CharacterDocument }).document = doc;
      return character;
    } catch (e) {
      this.fail(e);
    }
  }

  private fail(e: unknown): never {
    const message = report(this.callbacks, e);
    throw e instanceof Error ? e : new Error(message);
  }
}
