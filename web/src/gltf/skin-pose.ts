// Writes Skeg's solved pose into a glTF's joint nodes, so the file's skinned meshes follow it.
//
// Skeg gives each bone a rest-relative rotation R (model space: the bone [a, c] points along
// R·(rest_c − rest_a)) and each joint a position. A glTF joint node has one rotation for all its
// children, so each joint takes the rotation of one bone: its primary outgoing bone (towards the
// child with the most joints below it, e.g. the spine for the hips), or for a leaf the bone that
// arrives at it. A node's posed world transform is then
//   rotation  R_J · W_rest(node),   position  p_J + R_J · (rest(node) − rest_J),
// and its local transform is that, seen from its parent's posed world transform. Positions are
// thus exact for every joint (the legs hang where Skeg put them even though the hips turn with
// the spine); non-joint nodes between joints keep their local transforms. Nothing is allocated
// per frame: module-scope scratch objects, as three.js addons do.

import { Matrix4, Quaternion, Vector3, type Object3D } from 'three';
import type { SkinRig } from './skin-rig.js';

const _q = new Quaternion();
const _qp = new Quaternion();
const _v = new Vector3();
const _p = new Vector3();
const _s = new Vector3();
const _m = new Matrix4();

interface PosedNode {
  node: Object3D;
  /** The Skeg joint this node belongs to. */
  joint: number;
  /** World rotation at rest. */
  restRotation: Quaternion;
  /** World position at rest minus the joint's rest position. */
  restOffset: Vector3;
}

/** Poses a glTF's joint nodes from a Skeg rig's bone rotations and joint positions. */
export class SkinPoser {
  /** Per joint: the bone whose rotation it takes (index into the skeleton's bones). */
  readonly jointBone: Int32Array;
  private readonly nodes: PosedNode[];
  private readonly restLocal: { node: Object3D; position: Vector3; quaternion: Quaternion }[];
  private readonly top: Object3D;
  /** Per bone: its pivot joint (the parent end). */
  private readonly pivots: Int32Array;
  /** Per joint: its first node's entry. */
  private readonly firstNode: PosedNode[];
  /** The joint nodes with a known index in the file. */
  private readonly captured: { node: Object3D; index: number }[];

  /**
   * Records the rest pose of `rig`'s nodes: call it before anything moves them (GLTFLoader's
   * result as loaded, or after `reset()`).
   */
  constructor(rig: SkinRig) {
    const names = rig.skeleton.joints.map((j) => j.name);
    const index = new Map(names.map((n, i) => [n, i]));
    const bones = rig.skeleton.bones.map(([a, c]) => [index.get(a)!, index.get(c)!] as const);
    this.pivots = Int32Array.from(bones, ([a]) => a);
    const below = new Int32Array(names.length).fill(1);
    for (let b = bones.length - 1; b >= 0; b--) below[bones[b]![0]] += below[bones[b]![1]]!;
    this.jointBone = new Int32Array(names.length).fill(-1);
    const best = new Int32Array(names.length).fill(0);
    for (const [b, [a, c]] of bones.entries()) {
      if (below[c]! > best[a]!) {
        best[a] = below[c]!;
        this.jointBone[a] = b;
      }
    }
    for (const [b, [, c]] of bones.entries()) if (this.jointBone[c]! < 0) this.jointBone[c] = b;

    const root = rig.joints[0]!.nodes[0]!;
    let top: Object3D = root;
    while (top.parent) top = top.parent;
    this.top = top;
    top.updateMatrixWorld(true);
    this.nodes = [];
    this.restLocal = [];
    for (const [j, joint] of rig.joints.entries()) {
      const rest = rig.skeleton.joints[j]!.position;
      for (const node of joint.nodes) {
        node.matrixWorld.decompose(_p, _q, _s);
        this.nodes.push({ node, joint: j, restRotation: _q.clone(), restOffset: _p.clone().sub(_v.fromArray(rest)) });
        this.restLocal.push({ node, position: node.position.clone(), quaternion: node.quaternion.clone() });
      }
    }
    this.firstNode = rig.joints.map((joint) => this.nodes.find((n) => n.node === joint.nodes[0])!);
    this.captured = rig.joints.flatMap((joint) => joint.nodes.flatMap((node, k) => (joint.identities[k]!.index >= 0 ? [{ node, index: joint.identities[k]!.index }] : [])));
    // Parents before children, so each node sees its parent's posed world matrix.
    const depth = (o: Object3D) => { let d = 0; for (let p = o.parent; p; p = p.parent) d++; return d; };
    this.nodes.sort((a, b) => depth(a.node) - depth(b.node));
  }

  /**
   * Sets every joint node's local position and quaternion from the pose: `rotations` is
   * `rig.boneRotations()` (x, y, z, w per bone), `positions` is `rig.positions()` (x, y, z per
   * joint, model space = the glTF scene's world space). Updates the joint nodes' world matrices (the renderer updates the rest).
   */
  apply(rotations: ArrayLike<number>, positions: ArrayLike<number>): void {
    for (const n of this.nodes) {
      const b = this.jointBone[n.joint]!;
      _q.set(rotations[4 * b]!, rotations[4 * b + 1]!, rotations[4 * b + 2]!, rotations[4 * b + 3]!);
      // World position: p_J + R·(rest offset); world rotation: R·W_rest.
      _p.copy(n.restOffset).applyQuaternion(_q);
      _p.x += positions[3 * n.joint]!;
      _p.y += positions[3 * n.joint + 1]!;
      _p.z += positions[3 * n.joint + 2]!;
      _q.multiply(n.restRotation);
      const node = n.node;
      const parent = node.parent;
      if (parent) {
        // Non-joint nodes between two joints are brought up to date on the way (their ancestors moved).
        parent.updateWorldMatrix(true, false);
        _p.applyMatrix4(_m.copy(parent.matrixWorld).invert());
        parent.matrixWorld.decompose(_v, _qp, _s);
        _q.premultiply(_qp.invert());
      }
      node.position.copy(_p);
      node.quaternion.copy(_q);
      node.updateMatrix();
      if (parent) node.matrixWorld.multiplyMatrices(parent.matrixWorld, node.matrix);
      else node.matrixWorld.copy(node.matrix);
    }
    // The joint nodes' world matrices are current (what skinning reads); the meshes and other
    // nodes below them are brought up to date by the renderer's own pass before drawing.
  }

  /**
   * Reads the nodes' current pose (after an AnimationMixer update, say) as Skeg's: each bone's
   * rest-relative rotation is its pivot node's world rotation relative to rest, written into
   * `rotations` (x, y, z, w per bone, as `rig.setPose` takes); returns the root's position in
   * `root` (x, y, z). Joints whose nodes only rotate in the clip land exactly on the nodes.
   */
  read(rotations: Float32Array, rootJoint: number, root: Float32Array): void {
    this.top.updateMatrixWorld(true);
    for (let b = 0; b < this.pivots.length; b++) {
      const n = this.firstNode[this.pivots[b]!]!;
      n.node.matrixWorld.decompose(_p, _q, _s);
      _q.multiply(_qp.copy(n.restRotation).invert()).normalize();
      rotations[4 * b] = _q.x;
      rotations[4 * b + 1] = _q.y;
      rotations[4 * b + 2] = _q.z;
      rotations[4 * b + 3] = _q.w;
    }
    const r = this.firstNode[rootJoint]!;
    r.node.matrixWorld.decompose(_p, _q, _s);
    _p.sub(_v.copy(r.restOffset).applyQuaternion(_q.multiply(_qp.copy(r.restRotation).invert())));
    root[0] = _p.x;
    root[1] = _p.y;
    root[2] = _p.z;
  }

  /** Indices in the file's `nodes` of the joint nodes `capture` records (nodes GLTFLoader made, in `rig` order). */
  get fileNodes(): number[] {
    return this.captured.map((c) => c.index);
  }

  /**
   * Copies the joint nodes' local transforms (as `apply` set them) into frame `frame` of a
   * clip laid out as `NodeClip` (translations frames × nodes × 3, rotations × 4), nodes in
   * `fileNodes` order.
   */
  capture(translations: Float32Array, rotations: Float32Array, frame: number): void {
    const n = this.captured.length;
    for (const [k, { node }] of this.captured.entries()) {
      node.position.toArray(translations, 3 * (frame * n + k));
      node.quaternion.toArray(rotations, 4 * (frame * n + k));
    }
  }

  /** The joint nodes' local transforms now (x, y, z, then x, y, z, w per node), for `restore`. */
  snapshot(): Float64Array {
    const out = new Float64Array(7 * this.restLocal.length);
    for (const [k, { node }] of this.restLocal.entries()) {
      node.position.toArray(out, 7 * k);
      node.quaternion.toArray(out, 7 * k + 3);
    }
    return out;
  }

  /** Puts the joint nodes back as `snapshot()` found them. */
  restore(saved: Float64Array): void {
    for (const [k, { node }] of this.restLocal.entries()) {
      node.position.fromArray(saved, 7 * k);
      node.quaternion.fromArray(saved, 7 * k + 3);
    }
    this.top.updateMatrixWorld(true);
  }

  /** Puts every joint node back at its rest local transform. */
  reset(): void {
    for (const r of this.restLocal) {
      r.node.position.copy(r.position);
      r.node.quaternion.copy(r.quaternion);
    }
    this.top.updateMatrixWorld(true);
  }
}
