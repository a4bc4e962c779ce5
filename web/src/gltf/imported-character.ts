// An imported rigged glTF as a Skeg character document: its rig (posed from its hips, knees and
// elbows limited to bend one way), no metaball body (the file's own skinned meshes are its
// look), and a walk when its joint names say where the feet and the head are. The mapping to the file's nodes is kept in the document
// (`gltf`), so a saved character or pose re-applies to the same file.

import type { CharacterDocument } from '../character.js';
import { withDefaultHinges, type DefaultHinge } from './hinge-limits.js';
import { humanoidGait, mapHumanoid, poseRoot, type HumanoidMap } from './humanoid.js';
import type { RiggedGltf } from './load.js';

/** The document of an imported character, and what the import found. */
export interface ImportedCharacter {
  document: CharacterDocument & { gltf: GltfBinding };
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
}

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
    },
  };
  const walk = gait ? `walks on Space (feet ${gait.leftFoot} / ${gait.rightFoot}, head ${gait.head})` : map.problem!;
  const summary = `${name}: ${rig.joints.length} joints, ${rig.skeleton.bones.length} bones, ${clips} clip${clips === 1 ? '' : 's'}; ${walk}`;
  return { document, map, hinges, summary };
}
