// The built-in characters, bundled into the library so that `character="penguin"` works on any
// page without fetching. The files in public/characters/ are the same documents.

import type { CharacterDocument } from './character.js';
import penguin from '../../public/characters/penguin.json';
import barbapapa from '../../public/characters/barbapapa.json';
import noseguy from '../../public/characters/noseguy.json';

/** Built-in character documents by name. */
export const BUILT_IN_CHARACTERS = {
  // JSON imports are typed loosely (number[] for positions); the WASM side validates them.
  penguin: penguin as unknown as CharacterDocument,
  barbapapa: barbapapa as unknown as CharacterDocument,
  noseguy: noseguy as unknown as CharacterDocument,
} as const;

export type BuiltInCharacter = keyof typeof BUILT_IN_CHARACTERS;

/** The names, in the order the app cycles through them. */
export const CHARACTER_NAMES = Object.keys(BUILT_IN_CHARACTERS) as BuiltInCharacter[];

export function isBuiltIn(name: string): name is BuiltInCharacter {
  return Object.prototype.hasOwnProperty.call(BUILT_IN_CHARACTERS, name);
}
