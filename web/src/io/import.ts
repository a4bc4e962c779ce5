// Bringing files in: a character file, or a bare skeleton file (the one `export.ts` writes, or
// any in the README's format). Everything is checked before the scene is touched: `planImport`
// validates and builds a trial character, so a bad file only ever produces a message naming the
// file and the place ("penguin-bad.json: skeleton: bone 3 ['kneeR', 'hop'] names joint 'hop',
// which does not exist") and the viewer keeps what it shows.
//
// A bare skeleton file becomes, in this order:
// 1. a pose of the current character, when it has the same joints (names, order), bones and
//    bone lengths (1e-4 m): the character stays (body, gait) and takes the file's pose, using
//    its bone rotations (`pose`, written by export) when they reproduce its joint positions;
// 2. otherwise a new character on that skeleton, keeping the current body (and gait) when every
//    bone the body's sources name exists in the file, else with an empty body (skeleton only).

import { Quaternion, Vector3 } from 'three';
import { Character, MAX_CHARACTER_BYTES, parseCharacter, type CharacterDocument } from '../character.js';
import { Rig, type SkeletonDocument } from '../rig.js';
import type { BodyDocument } from '../body.js';

/** Files above this size are refused before they are read (bytes). */
export const MAX_IMPORT_BYTES = MAX_CHARACTER_BYTES;
/** The skeleton reader's own limit, checked here before any WASM work. */
export const MAX_IMPORT_JOINTS = 10_000;

/** What an import will do. */
export interface ImportPlan {
  kind: 'character' | 'skeleton' | 'pose';
  /** The character document to show. */
  document: CharacterDocument;
  /** For `pose`: the root joint, its position (metres) and the bone rotations to apply. */
  pose?: { root: string; rootPosition: [number, number, number]; rotations: Float32Array };
  /** One line for the status: what was imported and what was kept. */
  note: string;
}

/** The message of an import that failed: `file: where: what`. */
export class ImportError extends Error {
  constructor(readonly fileName: string, detail: string) {
    super(`${fileName}: ${detail}`);
    this.name = 'ImportError';
  }
}

const message = (e: unknown) => (e instanceof Error ? e.message : String(e));

function lineColumn(text: string, offset: number): string {
  let line = 1;
  let last = -1;
  for (let i = 0; i < offset && i < text.length; i++) {
    if (text.charCodeAt(i) === 10) {
      line++;
      last = i;
    }
  }
  return `line ${line}, column ${offset - last}`;
}

/** JSON.parse with a message that says where: V8 names a position only for some errors. */
function parseJson(text: string): unknown {
  // A byte-order mark, as some Windows editors save it, is not part of the JSON.
  if (text.charCodeAt(0) === 0xfeff) text = text.slice(1);
  try {
    return JSON.parse(text);
  } catch (e) {
    const m = message(e);
    if (/\bline \d+/.test(m)) throw new Error(`not valid JSON: ${m}`);
    const at = /position (\d+)/.exec(m);
    if (at) throw new Error(`not valid JSON: ${m} (${lineColumn(text, Number(at[1]))})`);
    const nan = /[:[,]\s*(-?(?:NaN|Infinity))\b/.exec(text);
    if (nan) throw new Error(`not valid JSON: ${nan[1]} is not a JSON number (${lineColumn(text, nan.index + nan[0].indexOf(nan[1]!))}); write a finite number`);
    if (/end of JSON input|Unterminated|Expected/.test(m)) throw new Error(`not valid JSON: the text ends early (${lineColumn(text, text.length)}): is the file truncated? (${m})`);
    throw new Error(`not valid JSON: ${m}`);
  }
}

function show(v: unknown): string {
  const s = v === undefined ? 'nothing' : JSON.stringify(v) ?? String(v);
  return s.length > 40 ? `${s.slice(0, 37)}…` : s;
}

const isObject = (v: unknown): v is Record<string, unknown> => v !== null && typeof v === 'object' && !Array.isArray(v);

/**
 * Checks the shape of a skeleton document (types and sizes; names and the tree are checked by
 * the WASM reader) with messages that point at the joint or bone.
 * @throws Error "joint 2 ('kneeL'): position[1] must be a finite number, got null"
 */
export function checkSkeletonShape(sk: unknown): asserts sk is SkeletonDocument {
  if (!isObject(sk)) throw new Error(`expected an object with "joints" and "bones", got ${show(sk)}`);
  if (!Array.isArray(sk.joints)) throw new Error(`"joints" must be an array, got ${show(sk.joints)}`);
  if (!Array.isArray(sk.bones)) throw new Error(`"bones" must be an array, got ${show(sk.bones)}`);
  const n = sk.joints.length;
  if (n > MAX_IMPORT_JOINTS) throw new Error(`${n.toLocaleString('en')} joints; the limit is ${MAX_IMPORT_JOINTS.toLocaleString('en')}`);
  sk.joints.forEach((j: unknown, i) => {
    if (!isObject(j)) throw new Error(`joint ${i} must be an object {name, position}, got ${show(j)}`);
    if (typeof j.name !== 'string') throw new Error(`joint ${i}: "name" must be a string, got ${show(j.name)}`);
    const where = `joint ${i} ('${j.name}')`;
    if (!Array.isArray(j.position) || j.position.length !== 3) throw new Error(`${where}: "position" must be [x, y, z], got ${show(j.position)}`);
    j.position.forEach((x: unknown, k) => {
      if (typeof x !== 'number' || !Number.isFinite(x)) throw new Error(`${where}: position[${k}] must be a finite number (metres), got ${show(x)}`);
    });
  });
  sk.bones.forEach((b: unknown, i) => {
    if (!Array.isArray(b) || b.length !== 2 || typeof b[0] !== 'string' || typeof b[1] !== 'string') throw new Error(`bone ${i} must be a pair of joint names ["a", "b"], got ${show(b)}`);
  });
  if (sk.root !== undefined && typeof sk.root !== 'string') throw new Error(`"root" must be a joint name, got ${show(sk.root)}`);
}

/** Validates a skeleton in WASM (cycles, unknown joints, zero-length bones, limits…). */
function checkSkeleton(sk: SkeletonDocument): void {
  Rig.fromJSON(sk).dispose();
}

const boneKey = (a: string, b: string) => (a < b ? `${a}\u0000${b}` : `${b}\u0000${a}`);

function distance(a: readonly number[], b: readonly number[]): number {
  return Math.hypot(a[0]! - b[0]!, a[1]! - b[1]!, a[2]! - b[2]!);
}

/** Same joints (names, order), same bones (order) and the same bone lengths within `tol` metres. */
export function sameSkeleton(a: SkeletonDocument, b: SkeletonDocument, tol = 1e-4): boolean {
  if (a.joints.length !== b.joints.length || a.bones.length !== b.bones.length) return false;
  if (a.joints.some((j, i) => j.name !== b.joints[i]!.name)) return false;
  if (a.bones.some(([x, y], i) => x !== b.bones[i]![0] || y !== b.bones[i]![1])) return false;
  const pa = new Map(a.joints.map((j) => [j.name, j.position]));
  const pb = new Map(b.joints.map((j) => [j.name, j.position]));
  return a.bones.every(([x, y]) => Math.abs(distance(pa.get(x)!, pa.get(y)!) - distance(pb.get(x)!, pb.get(y)!)) <= tol);
}

const _r = new Vector3();
const _p = new Vector3();
const _q = new Quaternion();

/** Poses `rest` to the joint positions of `posed`; returns the rotations and the largest miss (m). */
function fitPose(rest: SkeletonDocument, posed: SkeletonDocument, rotations: Float32Array | null): { rotations: Float32Array; error: number } {
  const rig = Rig.fromJSON(rest);
  try {
    const root = posed.root ?? posed.joints[0]!.name;
    rig.setRoot(root);
    const target = posed.joints.map((j) => j.position);
    const rootPosition = target[rig.jointIndex(root)]!;
    const tryPose = (q: Float32Array) => {
      rig.setPose(q, [rootPosition[0], rootPosition[1], rootPosition[2]]);
      const p = rig.positions();
      let error = 0;
      target.forEach((t, i) => (error = Math.max(error, distance([p[3 * i]!, p[3 * i + 1]!, p[3 * i + 2]!], t))));
      return error;
    };
    if (rotations) {
      const error = tryPose(rotations);
      if (error < 1e-4) return { rotations, error };
    }
    // Shortest arcs from each rest bone direction to the posed one (twist is not in positions).
    const ra = new Map(rest.joints.map((j) => [j.name, j.position]));
    const pa = new Map(posed.joints.map((j) => [j.name, j.position]));
    const q = new Float32Array(4 * rest.bones.length);
    rest.bones.forEach(([a, b], i) => {
      const r0 = ra.get(a)!, r1 = ra.get(b)!, p0 = pa.get(a)!, p1 = pa.get(b)!;
      _r.set(r1[0] - r0[0], r1[1] - r0[1], r1[2] - r0[2]).normalize();
      _p.set(p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]).normalize();
      _q.setFromUnitVectors(_r, _p);
      q.set([_q.x, _q.y, _q.z, _q.w], 4 * i);
    });
    return { rotations: q, error: tryPose(q) };
  } finally {
    rig.dispose();
  }
}

/** Every bone the body's sources are bound to exists in the skeleton (either direction). */
function bodyFits(body: BodyDocument, sk: SkeletonDocument): boolean {
  const bones = new Set(sk.bones.map(([a, b]) => boneKey(a, b)));
  return body.sources.every((s) => !s.bone || bones.has(boneKey(s.bone[0], s.bone[1])));
}

/** Builds and frees a character: every error a real build would give, with its part's prefix. */
function tryBuild(doc: CharacterDocument): void {
  Character.fromJSON(doc).dispose();
}

function planSkeleton(fileName: string, sk: SkeletonDocument & { pose?: { rotations?: unknown } }, current: CharacterDocument | null): ImportPlan {
  const base = fileName.replace(/\.[^.]*$/, '') || 'skeleton';
  if (current && sameSkeleton(current.skeleton, sk)) {
    const stored = sk.pose && Array.isArray(sk.pose.rotations) && sk.pose.rotations.length === 4 * sk.bones.length && sk.pose.rotations.every((x) => typeof x === 'number' && Number.isFinite(x))
      ? Float32Array.from(sk.pose.rotations as number[])
      : null;
    const fit = fitPose(current.skeleton, sk, stored);
    if (fit.error > 1e-3) throw new Error(`skeleton: the pose does not fit ${current.name} (${(fit.error * 1000).toFixed(1)} mm off)`);
    const root = sk.root ?? sk.joints[0]!.name;
    const p = sk.joints.find((j) => j.name === root)!.position;
    return { kind: 'pose', document: current, pose: { root, rootPosition: [p[0], p[1], p[2]], rotations: fit.rotations }, note: `pose of ${current.name} from ${fileName}` };
  }
  const name = typeof sk.name === 'string' && sk.name ? sk.name : base;
  const { pose: _pose, ...skeleton } = sk;
  if (current && bodyFits(current.body, sk)) {
    const withGait: CharacterDocument = { name, description: `skeleton from ${fileName}, body of ${current.name}`, skeleton, body: current.body, gait: current.gait };
    if (!current.gait) delete withGait.gait;
    try {
      tryBuild(withGait);
      return { kind: 'skeleton', document: withGait, note: `skeleton ${name} from ${fileName} with the body${withGait.gait ? ' and walk' : ''} of ${current.name}` };
    } catch {
      const bodyOnly: CharacterDocument = { name, description: withGait.description, skeleton, body: current.body };
      try {
        tryBuild(bodyOnly);
        return { kind: 'skeleton', document: bodyOnly, note: `skeleton ${name} from ${fileName} with the body of ${current.name} (its walk does not fit)` };
      } catch {
        /* the body does not fit either: skeleton only */
      }
    }
  }
  const bare: CharacterDocument = { name, description: `skeleton from ${fileName}`, skeleton, body: { sources: [] } };
  tryBuild(bare);
  return { kind: 'skeleton', document: bare, note: `skeleton ${name} from ${fileName} (skeleton only: the current body names bones it lacks)` };
}

/**
 * Decides what the file's text becomes, validating everything first.
 * @throws ImportError "file: where: what" for any problem; nothing is changed
 */
export function planImport(fileName: string, text: string, current: CharacterDocument | null): ImportPlan {
  try {
    if (text.length > MAX_IMPORT_BYTES) throw new Error(`the file has ${text.length.toLocaleString('en')} characters; the limit is ${MAX_IMPORT_BYTES.toLocaleString('en')}`);
    const doc = parseJson(text);
    if (!isObject(doc)) throw new Error(`expected a character file {name, skeleton, body} or a skeleton file {joints, bones}, got ${show(doc)}`);
    if ('skeleton' in doc) {
      try {
        checkSkeletonShape(doc.skeleton);
      } catch (e) {
        throw new Error(`skeleton: ${message(e)}`);
      }
      const character = parseCharacter(doc as unknown as CharacterDocument);
      tryBuild(character);
      return { kind: 'character', document: character, note: `character ${character.name} from ${fileName}` };
    }
    if ('joints' in doc || 'bones' in doc) {
      try {
        checkSkeletonShape(doc);
        checkSkeleton(doc);
      } catch (e) {
        throw new Error(`skeleton: ${message(e)}`);
      }
      return planSkeleton(fileName, doc, current);
    }
    throw new Error(`expected a character file {name, skeleton, body} or a skeleton file {joints, bones}; found the fields ${Object.keys(doc).slice(0, 6).join(', ') || 'none'}`);
  } catch (e) {
    throw e instanceof ImportError ? e : new ImportError(fileName, message(e));
  }
}

/**
 * Reads a picked or dropped file's text, refusing large files before reading them.
 * @throws ImportError for a file above MAX_IMPORT_BYTES or one that cannot be read
 */
export async function readImportFile(file: Blob & { name?: string }): Promise<string> {
  const name = file.name ?? 'file';
  if (file.size > MAX_IMPORT_BYTES) {
    const mb = (x: number) => `${(x / (1 << 20)).toFixed(1)} MB`;
    throw new ImportError(name, `the file is ${mb(file.size)}; the limit is ${mb(MAX_IMPORT_BYTES)} (character and skeleton files are a few kB: a file this size would not be usable)`);
  }
  try {
    return await file.text();
  } catch (e) {
    throw new ImportError(name, `could not read the file: ${message(e)}`);
  }
}

/** What applying an import needs from the viewer (the library's `Viewer` fits). */
export interface ImportTarget {
  readonly settings: { mode: 'interactive' | 'walk' | 'build' };
  applySettings(patch: { mode: 'interactive' }): void;
  setCharacter(doc: CharacterDocument): Character;
  setRoot(name: string): void;
  setPose(rotations: ArrayLike<number>, rootPosition: [number, number, number]): void;
}

/**
 * Shows a planned import. A pose switches to interactive mode first (walk mode starts from the
 * rest pose) and rebuilds the character before posing it.
 */
export function applyImport(viewer: ImportTarget, plan: ImportPlan): void {
  if (plan.kind !== 'pose' || !plan.pose) {
    viewer.setCharacter(plan.document);
    return;
  }
  if (viewer.settings.mode !== 'interactive') viewer.applySettings({ mode: 'interactive' });
  viewer.setCharacter(plan.document);
  viewer.setRoot(plan.pose.root);
  viewer.setPose(plan.pose.rotations, plan.pose.rootPosition);
}

/** Reads, plans and applies a file; returns the plan. @throws ImportError (the scene is unchanged) */
export async function importFile(viewer: ImportTarget & { readonly character: Character | null }, file: Blob & { name?: string }): Promise<ImportPlan> {
  const text = await readImportFile(file);
  const plan = planImport(file.name ?? 'file', text, viewer.character?.document ?? null);
  try {
    applyImport(viewer, plan);
  } catch (e) {
    throw new ImportError(file.name ?? 'file', message(e));
  }
  return plan;
}
