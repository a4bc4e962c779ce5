// An imported rigged glTF as a Skeg character document: its rig (posed from its hips, knees and
// elbows limited to bend one way), no metaball body (the file's own skinned meshes are its
// look), and a walk when its joint names say where the feet and the head are. The mapping to the file's nodes is kept in the document
// (`gltf`), so a saved character or pose re-applies to the same file.

import type { CharacterDocument } from '../character.js';
import { withDefaultHinges, type DefaultHinge } from './hinge-limits.js';
import type { GaitDocument } from '../gait.js';
import { humanoidGait, mapHumanoid, mappingProblem, poseRoot, type HumanoidMap, type HumanoidRoles } from './humanoid.js';
import { limbChains } from './limb-chains.js';
import type { RiggedGltf } from './load.js';

/** The document of an imported character, and what the import found. */
export interface ImportedCharacter {
  document: ImportedDocument;
  map: HumanoidMap;
  /** The knees and elbows given a hinge limit (they bend one way only). */
  hinges: DefaultHinge[];
  /** One line for the status: joints, bones, clips, the walk or why there is none. */
  summary: string;
}

/** Where each Skeg joint is in the file: the node names it drives (the first one places it). */
export interface GltfBinding {
  file: string;
  displayScale: number;
  joints: Record<string, string[]>;
  /** The joints the walk uses (detected from names, or edited); a missing role cannot walk. */
  mapping: HumanoidRoles;
  /** Per joint in a limb: the default IK chain length of a drag (see limb-chains.ts). */
  chains: Record<string, number>;
}

/** The document of an imported character. */
export type ImportedDocument = CharacterDocument & { gltf: GltfBinding };

/** The character document of `imported` (see the module comment). */
export function importedCharacter(imported: RiggedGltf): ImportedCharacter {
  const { rig } = imported;
  const map = mapHumanoid(rig.skeleton);
  const name = imported.fileName.replace(/^.*[\\/]/, '').replace(/\.(glb|gltf)$/i, '');
  const { skeleton: limited, hinges } = withDefaultHinges(rig.skeleton, map);
  const skeleton = { ...limited, root: poseRoot(rig.skeleton, map) };
  const gait = map.problem ? undefined : humanoidGait(rig.skeleton, map);
  const clips = imported.gltf.animations.length;
  const document = {
    name,
    description: `imported from ${imported.fileName}`,
    skeleton,
    body: { sources: [] },
    ...(gait ? { gait } : {}),
    gltf: {
      file: imported.fileName,
      displayScale: imported.displayScale,
      joints: Object.fromEntries(rig.joints.map((j) => [j.name, j.identities.map((i) => i.name || `node ${i.index}`)])),
      mapping: { leftFoot: map.leftFoot, rightFoot: map.rightFoot, head: map.head, hips: map.hips, ...(map.facing !== undefined ? { facing: map.facing } : {}) },
      chains: limbChains(skeleton, skeleton.root),
    },
  };
  const walk = gait ? walksOn(gait) : map.problem!;
  const summary = `${name}: ${rig.joints.length} joints, ${rig.skeleton.bones.length} bones, ${clips} clip${clips === 1 ? '' : 's'}; ${walk}`;
  return { document, map, hinges, summary };
}

/**
 * `document` with its humanoid mapping replaced by `roles` (role → joint name; a role left out
 * cannot walk): the walk is derived again from it, and the mapping saved in `gltf.mapping`.
 *
 * # Errors
 * Throws an Error naming a joint the skeleton does not have; nothing changes.
 */
export function remapCharacter(document: ImportedDocument, roles: HumanoidRoles): { document: ImportedDocument; summary: string } {
  if (!document.gltf?.mapping) throw new Error(`${document.name} has no humanoid mapping: only an imported glTF has one`);
  const names = new Set(document.skeleton.joints.map((j) => j.name));
  for (const role of ['leftFoot', 'rightFoot', 'head', 'hips'] as const) {
    const joint = roles[role];
    if (joint !== undefined && !names.has(joint)) throw new Error(`${document.name} has no joint '${joint}' to be its ${role}`);
  }
  if (roles.facing !== undefined && !(Number.isFinite(roles.facing) && Math.abs(roles.facing) <= 2 * Math.PI)) throw new Error(`${document.name}: facing must be a heading in radians within ±2π, got ${roles.facing}`);
  const mapping: HumanoidRoles = { leftFoot: roles.leftFoot, rightFoot: roles.rightFoot, head: roles.head, hips: roles.hips, ...(roles.facing ? { facing: roles.facing } : {}) };
  const problem = mappingProblem(mapping);
  const { gait: _, ...rest } = document;
  const gait = problem ? undefined : humanoidGait(document.skeleton, { ...mapping, hinges: [], problem });
  const next: ImportedDocument = { ...rest, ...(gait ? { gait } : {}), gltf: { ...document.gltf, mapping } };
  const walk = gait ? walksOn(gait) : problem!;
  return { document: next, summary: `${document.name}: mapping edited; ${walk}` };
}

/** What the status says of a mapped walk: the feet, the head and, when not +z, where it faces. */
function walksOn(gait: GaitDocument): string {
  const h = gait.heading ?? 0;
  const names: [number, string][] = [[Math.PI, '−z'], [Math.PI / 2, '+x'], [-Math.PI / 2, '−x']];
  const facing = h === 0 ? '' : `, facing ${names.find(([a]) => Math.abs(a - h) < 1e-9)?.[1] ?? `${Math.round((h * 180) / Math.PI)}°`}`;
  return `walks on Space (feet ${gait.leftFoot} / ${gait.rightFoot}, head ${gait.head}${facing})`;
}

/** The default IK chain length of a drag of `joint` of an imported character (0 for every other character: all bones). */
export function defaultChain(document: CharacterDocument, joint: string): number {
  return (document as Partial<ImportedDocument>).gltf?.chains?.[joint] ?? 0;
}
