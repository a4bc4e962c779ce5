// An imported rigged glTF written back out with what was posed or walked in Skeg as clips:
// its own meshes, materials, textures, morph targets, skins and clips are kept (glTF-Transform
// reads and writes the file; nothing is re-encoded). Files from real tools often carry faults
// that three.js tolerates and glTF-Validator reports, and a file we write must have none:
// - a skinned mesh under a transformed node (NODE_SKINNED_MESH_NON_ROOT / LOCAL_TRANSFORMS),
//   whose transforms no player applies: the node moves to the scene root, untransformed;
// - weights that do not sum to 1 (ACCESSOR_WEIGHTS_NON_NORMALIZED): normalised, in float.

import { Document, WebIO, type Accessor, type Node } from '@gltf-transform/core';
import { KHRMeshQuantization, quantiseRotations } from './compact-gltf.js';

/** Local transforms of a file's joint nodes over a clip, as Skeg's pose put them. */
export interface NodeClip {
  name: string;
  fps: number;
  /** The posed nodes, by index in the file's `nodes` (only those that move the skin get channels: `addNodeClip`). */
  nodes: readonly number[];
  /** frames × nodes × (x, y, z). */
  translations: Float32Array;
  /** frames × nodes × (x, y, z, w). */
  rotations: Float32Array;
}

/** What was changed to make the file valid. */
export interface RiggedExportReport {
  /** Skinned meshes moved to the scene root. */
  rootedMeshes: number;
  /** Vertices whose weights did not sum to 1 (within 1e-6). */
  normalisedVertices: number;
  /** Clips left out because they move no node from its rest (set only when there are some). */
  omitted?: string[];
}

/**
 * `source` (the imported .glb or .gltf bytes) with `clips` added; `compact` writes their
 * rotations in int16 (the file's own meshes and clips stay as they are). A clip that leaves
 * every node at rest is left out (a glTF animation must have channels).
 *
 * # Errors
 * Throws when a clip names a node the file lacks or its sizes disagree.
 */
export async function riggedGlb(source: Uint8Array, clips: readonly NodeClip[], report?: RiggedExportReport, options: { compact?: boolean } = {}): Promise<Uint8Array> {
  // Quantised files (ours, gltfpack's) are read and written back as they are.
  const io = new WebIO().registerExtensions([KHRMeshQuantization]);
  // A .gltf (its buffers and images embedded as data: URIs, as the import requires) is JSON text.
  const doc = isGlb(source) ? await io.readBinary(source) : await io.readJSON({ json: JSON.parse(new TextDecoder().decode(source)) as never, resources: {} });
  const r = report ?? { rootedMeshes: 0, normalisedVertices: 0 };
  r.rootedMeshes = rootSkinnedMeshes(doc);
  r.normalisedVertices = normaliseWeights(doc);
  const nodes = doc.getRoot().listNodes();
  const buffer = doc.getRoot().listBuffers()[0] ?? doc.createBuffer();
  const carriers = carrierNodes(doc);
  for (const clip of clips) {
    if (!addNodeClip(doc, buffer, clip, nodes, carriers, options.compact === true)) (r.omitted ??= []).push(clip.name);
  }
  return io.writeBinary(doc);
}

/** Whether `bytes` start as a .glb (its magic, "glTF"); else they may be .gltf text. */
export function isGlb(bytes: Uint8Array): boolean {
  return bytes.byteLength >= 4 && new DataView(bytes.buffer, bytes.byteOffset, 4).getUint32(0, true) === 0x46546c67;
}

/**
 * The nodes whose motion moves something drawn: every skin joint, every node with a mesh, and
 * their ancestors. Any other node (a bare chain end, `LowerLeg.L_end`: no skin joint, nothing
 * below it) carries nothing, however it turns.
 */
function carrierNodes(doc: Document): Set<Node> {
  const carriers = new Set<Node>();
  const mark = (node: Node | null) => {
    for (let n = node; n && !carriers.has(n); n = n.getParentNode()) carriers.add(n);
  };
  for (const skin of doc.getRoot().listSkins()) for (const joint of skin.listJoints()) mark(joint);
  for (const node of doc.getRoot().listNodes()) if (node.getMesh()) mark(node);
  return carriers;
}

/**
 * Adds `clip` to `doc`; false when it moves no node (then nothing is added). Only `carriers`
 * get channels: the skin follows its joints alone, so a node that is no joint and carries none
 * (a chain's `_end` node, which SkinPoser turns with the bone it rides on) is left at rest.
 * Players then show the same skin, and Blender, which makes each animated node that is not a
 * bone an empty with an action of its own, imports the clip as one action of the armature.
 */
function addNodeClip(doc: Document, buffer: ReturnType<Document['createBuffer']>, clip: NodeClip, nodes: Node[], carriers: ReadonlySet<Node>, compact: boolean): boolean {
  const n = clip.nodes.length;
  const frames = clip.rotations.length / (4 * n);
  if (!(frames >= 1) || clip.translations.length !== frames * n * 3) throw new Error(`clip '${clip.name}': ${clip.translations.length} translations and ${clip.rotations.length} rotations for ${n} nodes`);
  if (!(clip.fps > 0)) throw new Error(`clip '${clip.name}': fps must be positive, got ${clip.fps}`);
  const input = doc.createAccessor().setType('SCALAR').setArray(Float32Array.from({ length: frames }, (_, k) => k / clip.fps)).setBuffer(buffer);
  const animation = doc.createAnimation(clip.name);
  clip.nodes.forEach((index, k) => {
    const node = nodes[index];
    if (!node) throw new Error(`clip '${clip.name}': the file has no node ${index}`);
    if (!carriers.has(node)) return;
    const t = new Float32Array(3 * frames);
    const q = new Float32Array(4 * frames);
    for (let f = 0; f < frames; f++) {
      t.set(clip.translations.subarray(3 * (f * n + k), 3 * (f * n + k) + 3), 3 * f);
      q.set(clip.rotations.subarray(4 * (f * n + k), 4 * (f * n + k) + 4), 4 * f);
      // Same hemisphere as the previous key: interpolation takes the short way.
      if (f > 0 && q[4 * f]! * q[4 * f - 4]! + q[4 * f + 1]! * q[4 * f - 3]! + q[4 * f + 2]! * q[4 * f - 2]! + q[4 * f + 3]! * q[4 * f - 1]! < 0) {
        for (let c = 0; c < 4; c++) q[4 * f + c] = -q[4 * f + c]!;
      }
    }
    // A node the clip never moves from its rest transform (a joint the walk leaves still, say)
    // gets no channels either: players leave it at rest.
    if (atRest(node, t, q)) return;
    for (const [path, type, array] of [['translation', 'VEC3', t], ['rotation', 'VEC4', compact ? quantiseRotations(q) : q]] as const) {
      const output = doc.createAccessor().setType(type).setArray(array).setNormalized(array !== t && compact).setBuffer(buffer);
      const sampler = doc.createAnimationSampler().setInput(input).setOutput(output).setInterpolation('LINEAR');
      animation.addSampler(sampler).addChannel(doc.createAnimationChannel().setTargetNode(node).setTargetPath(path).setSampler(sampler));
    }
  });
  // A clip that moves nothing (a still pose at rest) is not written: an animation without
  // channels is invalid glTF (EMPTY_ENTITY), and its input times would be left unused.
  if (animation.listChannels().length === 0) {
    animation.dispose();
    input.dispose();
    return false;
  }
  return true;
}

/**
 * Skinned meshes' nodes moved to the scene root, untransformed. The glTF spec ignores a skinned
 * mesh's own and parents' transforms (its vertices follow the joints alone), and so do three.js
 * (it binds with the identity) and other players: the file looks the same and validates.
 */
function rootSkinnedMeshes(doc: Document): number {
  let moved = 0;
  const scene = doc.getRoot().getDefaultScene() ?? doc.getRoot().listScenes()[0];
  for (const node of doc.getRoot().listNodes()) {
    if (!node.getSkin() || !node.getMesh()) continue;
    const parent = node.getParentNode();
    const [t, r, s] = [node.getTranslation(), node.getRotation(), node.getScale()];
    const untransformed = t.every((v) => v === 0) && r[3] === 1 && s.every((v) => v === 1);
    if (!parent && untransformed) continue;
    node.setTranslation([0, 0, 0]).setRotation([0, 0, 0, 1]).setScale([1, 1, 1]);
    if (parent) parent.removeChild(node);
    scene?.addChild(node);
    moved++;
  }
  return moved;
}

/** Every WEIGHTS_n set summing to 1 per vertex, in float (the largest weight takes the rounding). */
function normaliseWeights(doc: Document): number {
  let fixed = 0;
  const done = new Set<Accessor>();
  for (const mesh of doc.getRoot().listMeshes()) {
    for (const prim of mesh.listPrimitives()) {
      const sets = prim.listSemantics().filter((s) => s.startsWith('WEIGHTS_')).sort().map((s) => prim.getAttribute(s)!);
      if (sets.length === 0 || sets.some((a) => done.has(a))) continue;
      sets.forEach((a) => done.add(a));
      const count = sets[0]!.getCount();
      const arrays = sets.map(() => new Float32Array(count * 4));
      const el: number[] = [];
      for (let i = 0; i < count; i++) {
        let sum = 0;
        sets.forEach((a, s) => { a.getElement(i, el); arrays[s]!.set(el, 4 * i); sum += el[0]! + el[1]! + el[2]! + el[3]!; });
        let bigSet = 0;
        let bigC = 0;
        for (let s = 0; s < sets.length; s++) {
          for (let c = 0; c < 4; c++) {
            const w = sum > 0 ? arrays[s]![4 * i + c]! / sum : s === 0 && c === 0 ? 1 : 0;
            arrays[s]![4 * i + c] = w;
            if (w > arrays[bigSet]![4 * i + bigC]!) [bigSet, bigC] = [s, c];
          }
        }
        let rest = 0;
        for (let s = 0; s < sets.length; s++) for (let c = 0; c < 4; c++) if (s !== bigSet || c !== bigC) rest += arrays[s]![4 * i + c]!;
        arrays[bigSet]![4 * i + bigC] = Math.fround(1 - rest);
        if (Math.abs(sum - 1) > 1e-6) fixed++;
      }
      sets.forEach((a, s) => a.setArray(arrays[s]!).setNormalized(false));
    }
  }
  return fixed;
}

/**
 * Whether every frame of `t` (x, y, z) and `q` (x, y, z, w) is `node`'s own rest translation
 * and rotation to float32 precision: a translation within 2·10⁻⁷ of its own length (a float's
 * rounding is 6·10⁻⁸), a rotation within 10⁻⁶ rad. Tolerances in the node's own units or an
 * absolute floor would let real motion through under a scaled parent (the robot's ×100
 * armature: 0.02 mm as shown went without channels).
 */
function atRest(node: Node, t: Float32Array, q: Float32Array): boolean {
  const [tx, ty, tz] = node.getTranslation();
  const [qx, qy, qz, qw] = node.getRotation();
  const eps = 2e-7 * Math.hypot(tx, ty, tz) + 1e-30;
  const restNorm = Math.hypot(qx, qy, qz, qw);
  for (let f = 0; f < t.length / 3; f++) {
    if (Math.abs(t[3 * f]! - tx) > eps || Math.abs(t[3 * f + 1]! - ty) > eps || Math.abs(t[3 * f + 2]! - tz) > eps) return false;
    const [x, y, z, w] = [q[4 * f]!, q[4 * f + 1]!, q[4 * f + 2]!, q[4 * f + 3]!];
    const cos = Math.abs(x * qx + y * qy + z * qz + w * qw) / (restNorm * Math.hypot(x, y, z, w));
    // cos(θ/2) ≥ 1 − θ²/8: θ ≤ 10⁻⁶ rad.
    if (cos < 1 - 1.25e-13) return false;
  }
  return true;
}
