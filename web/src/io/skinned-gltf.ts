// A Skeg character as a rigged, skinned, animated glTF 2.0 that other tools play (three.js,
// Blender), written with glTF-Transform (the same code in the
// browser and in Node, so the app, the element and the command line write identical files).
//
// Skeg turns each bone on its own; a glTF node turns all its children at once. So every joint
// is a node at the joint, named after it, turning with its primary bone (the one towards the
// child with the most joints below it; a leaf turns with the bone arriving at it), and each
// other bone leaving a joint gets a branch node `joint>child` at that joint, which turns by the
// difference. Every joint is then exactly where Skeg put it, with rotation tracks only and one
// translation track on the root. Rest rotations are the identity, so a node's rest translation
// is its joint's offset from its parent's, and the inverse bind matrices are translations.

import { Document, WebIO, type Node } from '@gltf-transform/core';
import { localRotation, planNodes, type ExportClip, type ExportSkeleton, type NodePlan } from './node-plan.js';
import { KHRMeshQuantization, quantiseColors, quantiseNormals, quantisePositions, quantiseRotations, quantiseWeights, smallestUint } from './compact-gltf.js';

/** The body at rest, skinned to the bones. */
export interface ExportMesh {
  positions: Float32Array;
  normals?: Float32Array;
  /** Linear RGB, 3 per vertex. */
  colors?: Float32Array;
  indices: Uint32Array;
  /** Four bone indices per vertex (document bone order). */
  joints: Uint16Array;
  /** Four weights per vertex, summing to 1. */
  weights: Float32Array;
}

/** What to write. */
export interface SkinnedExport {
  name: string;
  skeleton: ExportSkeleton;
  mesh?: ExportMesh;
  clips: readonly ExportClip[];
  /** Written into asset.generator. */
  generator?: string;
  /** Small integers for the mesh and the rotations (KHR_mesh_quantization; see compact-gltf.ts). */
  compact?: boolean;
}

/** The glTF document of `input` (see the module comment). */
export function skinnedDocument(input: SkinnedExport): Document {
  const { skeleton } = input;
  const plan = planNodes(skeleton);
  const doc = new Document();
  doc.getRoot().getAsset().generator = input.generator ?? 'Skeg';
  const buffer = doc.createBuffer();
  const scene = doc.createScene(input.name);
  doc.getRoot().setDefaultScene(scene);
  const rest = (j: number) => [skeleton.rest[3 * j]!, skeleton.rest[3 * j + 1]!, skeleton.rest[3 * j + 2]!] as const;

  const nodes: Node[] = plan.nodes.map((p) => {
    const at = rest(p.joint);
    const from = p.parent >= 0 ? rest(plan.nodes[p.parent]!.joint) : [0, 0, 0];
    return doc.createNode(p.name).setTranslation([at[0] - from[0]!, at[1] - from[1]!, at[2] - from[2]!]);
  });
  plan.nodes.forEach((p, k) => (p.parent >= 0 ? nodes[p.parent]!.addChild(nodes[k]!) : scene.addChild(nodes[k]!)));

  if (input.mesh) {
    const m = input.mesh;
    const compact = input.compact === true;
    const accessor = (type: 'SCALAR' | 'VEC3' | 'VEC4' | 'MAT4', array: Float32Array | Int16Array | Int8Array | Uint8Array | Uint16Array | Uint32Array, normalized = false) =>
      doc.createAccessor().setType(type).setArray(array).setNormalized(normalized).setBuffer(buffer);
    const weights = compact ? quantiseWeights(m.weights) : normalisedWeights(m.weights);
    // A joint whose weight rounds to 0 is written as 0 (glTF-Validator warns otherwise).
    const joints = remapJoints(m.joints, weights, plan.boneNode);
    // Compact: the positions' dequantisation (p = offset + scale · q) rides in the bind matrices.
    const q = compact ? quantisePositions(m.positions) : null;
    const prim = doc.createPrimitive()
      .setAttribute('POSITION', q ? accessor('VEC3', q.array, true) : accessor('VEC3', m.positions))
      .setIndices(accessor('SCALAR', compact ? smallestUint(m.indices, m.positions.length / 3 - 1) : m.indices))
      .setAttribute('JOINTS_0', accessor('VEC4', compact ? smallestUint(joints, nodes.length - 1) : joints))
      .setAttribute('WEIGHTS_0', accessor('VEC4', weights, compact));
    if (m.normals) prim.setAttribute('NORMAL', compact ? accessor('VEC3', quantiseNormals(m.normals), true) : accessor('VEC3', m.normals));
    if (m.colors) prim.setAttribute('COLOR_0', compact ? accessor('VEC3', quantiseColors(m.colors), true) : accessor('VEC3', m.colors));
    if (compact) doc.createExtension(KHRMeshQuantization).setRequired(true);
    prim.setMaterial(doc.createMaterial(`${input.name} body`).setBaseColorFactor([1, 1, 1, 1]).setRoughnessFactor(0.6).setMetallicFactor(0));
    const ibm = new Float32Array(16 * nodes.length);
    const s = q?.scale ?? 1;
    const [ox, oy, oz] = q?.offset ?? [0, 0, 0];
    plan.nodes.forEach((p, k) => {
      const [x, y, z] = rest(p.joint);
      ibm.set([s, 0, 0, 0, 0, s, 0, 0, 0, 0, s, 0, ox - x, oy - y, oz - z, 1], 16 * k);
    });
    const skin = doc.createSkin(`${input.name} skin`).setSkeleton(nodes[0]!).setInverseBindMatrices(accessor('MAT4', ibm));
    for (const node of nodes) skin.addJoint(node);
    // The skinned mesh's node at the scene root, untransformed (glTF-Validator warns otherwise).
    scene.addChild(doc.createNode(`${input.name} body`).setMesh(doc.createMesh(`${input.name} body`).addPrimitive(prim)).setSkin(skin));
  }

  for (const clip of input.clips) addClip(doc, buffer, clip, plan, nodes, skeleton, input.compact === true);
  return doc;
}

/** `skinnedDocument` as .glb bytes. */
export async function skinnedGlb(input: SkinnedExport): Promise<Uint8Array> {
  return new WebIO().registerExtensions([KHRMeshQuantization]).writeBinary(skinnedDocument(input));
}

const _local = new Float32Array(4);

function addClip(doc: Document, buffer: ReturnType<Document['createBuffer']>, clip: ExportClip, plan: NodePlan, nodes: Node[], skeleton: ExportSkeleton, compact: boolean): void {
  const bones = skeleton.bones.length / 2;
  const frames = clip.roots.length / 3;
  if (frames < 1 || clip.rotations.length !== frames * bones * 4) throw new Error(`clip '${clip.name}': ${clip.rotations.length / 4} rotations for ${frames} frames of ${bones} bones`);
  if (!(clip.fps > 0)) throw new Error(`clip '${clip.name}': fps must be positive, got ${clip.fps}`);
  const times = Float32Array.from({ length: frames }, (_, k) => k / clip.fps);
  const input = doc.createAccessor().setType('SCALAR').setArray(times).setBuffer(buffer);
  const animation = doc.createAnimation(clip.name);
  plan.nodes.forEach((p, k) => {
    const out = new Float32Array(4 * frames);
    for (let f = 0; f < frames; f++) {
      const base = f * bones * 4;
      localRotation(p, clip.rotations, base, _local);
      // Same hemisphere as the previous key, so interpolation takes the short way.
      if (f > 0 && out[4 * f - 4]! * _local[0]! + out[4 * f - 3]! * _local[1]! + out[4 * f - 2]! * _local[2]! + out[4 * f - 1]! * _local[3]! < 0) {
        for (let c = 0; c < 4; c++) _local[c] = -_local[c]!;
      }
      out.set(_local, 4 * f);
    }
    const output = doc.createAccessor().setType('VEC4').setArray(compact ? quantiseRotations(out) : out).setNormalized(compact).setBuffer(buffer);
    const sampler = doc.createAnimationSampler().setInput(input).setOutput(output).setInterpolation('LINEAR');
    animation.addSampler(sampler).addChannel(doc.createAnimationChannel().setTargetNode(nodes[k]!).setTargetPath('rotation').setSampler(sampler));
  });
  const translation = doc.createAnimationSampler().setInput(input).setOutput(doc.createAccessor().setType('VEC3').setArray(Float32Array.from(clip.roots)).setBuffer(buffer)).setInterpolation('LINEAR');
  animation.addSampler(translation).addChannel(doc.createAnimationChannel().setTargetNode(nodes[0]!).setTargetPath('translation').setSampler(translation));
}

/** Bone indices → skin joint indices (the nodes turning with those bones); unused slots → 0. */
function remapJoints(joints: Uint16Array, weights: ArrayLike<number>, boneNode: Int32Array): Uint16Array {
  const out = new Uint16Array(joints.length);
  for (let i = 0; i < joints.length; i++) out[i] = weights[i]! > 0 ? boneNode[joints[i]!]! : 0;
  return out;
}

/** Weights summing to 1 in float32 (the largest takes the rounding), as glTF-Validator checks. */
function normalisedWeights(weights: Float32Array): Float32Array {
  const out = new Float32Array(weights.length);
  for (let v = 0; v < weights.length; v += 4) {
    const sum = weights[v]! + weights[v + 1]! + weights[v + 2]! + weights[v + 3]!;
    let big = v;
    for (let c = 0; c < 4; c++) {
      out[v + c] = sum > 0 ? weights[v + c]! / sum : c === 0 ? 1 : 0;
      if (out[v + c]! > out[big]!) big = v + c;
    }
    out[big] = 0;
    out[big] = Math.fround(1 - (out[v]! + out[v + 1]! + out[v + 2]! + out[v + 3]!));
  }
  return out;
}
