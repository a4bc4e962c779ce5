// A character: the per-frame unit of the app, from one character file (skeleton + body +
// gait). `tick(dt)` walks and solves; `polygonize()` re-meshes the metaball body.

import { LIMITS } from './generated/layout.js';
import { Body, type BodyDocument, type PolygonizeOptions, type PolygonizeResult } from './body.js';
import { Gait, type GaitDocument } from './gait.js';
import { Rig, type SkeletonDocument } from './rig.js';

/** A character file (README, "Character file format"). */
export interface CharacterDocument {
  name: string;
  description?: string;
  skeleton: SkeletonDocument;
  body: BodyDocument;
  gait?: GaitDocument;
}

/** The largest character file accepted (bytes of JSON text; rust/src/limits.rs). */
export const MAX_CHARACTER_BYTES: number = LIMITS.MAX_CHARACTER_BYTES;

function fail(part: string, e: unknown): never {
  throw new Error(`${part}: ${e instanceof Error ? e.message : String(e)}`);
}

/** Parses and checks the shape of a character file; the parts are validated by the WASM side. */
export function parseCharacter(input: CharacterDocument | string): CharacterDocument {
  let doc: unknown = input;
  if (typeof input === 'string') {
    if (input.length > MAX_CHARACTER_BYTES) throw new Error(`character file is ${input.length} bytes; the limit is ${MAX_CHARACTER_BYTES}`);
    try {
      // A byte-order mark (some Windows editors save one) is not part of the JSON.
      doc = JSON.parse(input.charCodeAt(0) === 0xfeff ? input.slice(1) : input);
    } catch (e) {
      fail('character file is not valid JSON', e);
    }
  }
  if (doc === null || typeof doc !== 'object' || Array.isArray(doc)) throw new Error('character file: expected a JSON object');
  const d = doc as Record<string, unknown>;
  if (typeof d.name !== 'string' || d.name.length === 0) throw new Error('character file: "name" must be a non-empty string');
  for (const key of ['skeleton', 'body'] as const) {
    if (d[key] === null || typeof d[key] !== 'object' || Array.isArray(d[key])) throw new Error(`character file: "${key}" must be an object`);
  }
  if (d.gait !== undefined && (d.gait === null || typeof d.gait !== 'object')) throw new Error('character file: "gait" must be an object');
  return doc as CharacterDocument;
}

/** A rig, its metaball body and (when the file has one) its walk. */
export class Character {
  readonly name: string;
  readonly description: string;
  readonly rig: Rig;
  readonly body: Body;
  readonly gait: Gait | null;
  /** The file it was built from (for re-building with other settings, and export). */
  readonly document: CharacterDocument;

  private constructor(doc: CharacterDocument, rig: Rig, body: Body, gait: Gait | null) {
    this.document = doc;
    this.name = doc.name;
    this.description = doc.description ?? '';
    this.rig = rig;
    this.body = body;
    this.gait = gait;
  }

  /**
   * Builds a character from a file's object or JSON text.
   * @throws Error whose message names the part at fault ("skeleton: …", "body: …", "gait: …");
   *   nothing is left allocated on error
   */
  static fromJSON(input: CharacterDocument | string): Character {
    const doc = parseCharacter(input);
    let rig: Rig | null = null;
    let body: Body | null = null;
    try {
      try {
        rig = Rig.fromJSON(doc.skeleton);
      } catch (e) {
        fail('skeleton', e);
      }
      try {
        const r = rig;
        body = Body.forRig({ jointNames: r.jointNames, bones: () => r.bones(), positions: () => r.positions(), boneRotations: () => r.boneRotations(), restPositions: r.restPositions() }, doc.body);
      } catch (e) {
        fail('body', e);
      }
      let gait: Gait | null = null;
      if (doc.gait) {
        try {
          gait = new Gait(rig, doc.gait);
        } catch (e) {
          const message = e instanceof Error ? e.message : String(e);
          throw new Error(message.startsWith('gait') ? message : `gait: ${message}`);
        }
      }
      return new Character(doc, rig, body, gait);
    } catch (e) {
      body?.dispose();
      rig?.dispose();
      throw e;
    }
  }

  /** Advances the walk by `dt` seconds (no-op for a character without a gait). */
  tick(dt: number): void {
    this.gait?.tick(dt);
  }

  /** One walk step (queued when a step is under way). */
  walk(): void {
    this.requireGait().walk();
  }

  setWalking(on: boolean): void {
    this.requireGait().setWalking(on);
  }

  /** Turns by `angle` radians (positive: to the character's left). */
  turn(angle: number): void {
    this.requireGait().turn(angle);
  }

  private requireGait(): Gait {
    if (!this.gait) throw new Error(`${this.name} has no gait in its file: it can be posed but not walked`);
    return this.gait;
  }

  /**
   * Places the body on the rig's pose and polygonises it (defaults from the body document).
   * Pass `out` to reuse a result object (no allocation per frame).
   */
  polygonize(options: PolygonizeOptions = {}, out?: PolygonizeResult): PolygonizeResult {
    this.body.place();
    const doc = this.document.body;
    const o = this.meshOptions;
    o.iso = options.iso ?? doc.iso;
    o.cellSize = options.cellSize ?? (options.resolution === undefined ? doc.cellSize : undefined);
    o.resolution = options.resolution ?? doc.resolution;
    return this.body.polygonize(o, out);
  }

  /** Reused by `polygonize` (the options are read at once, never kept). */
  private readonly meshOptions: PolygonizeOptions = {};

  /** The walk's state, or null without a gait. */
  state(): ReturnType<Gait['state']> | null {
    return this.gait?.state() ?? null;
  }

  /** Frees every WASM object; safe to call twice. */
  dispose(): void {
    this.gait?.dispose();
    this.body.dispose();
    this.rig.dispose();
  }
}
