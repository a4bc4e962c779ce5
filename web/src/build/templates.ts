// Starting points of the builder: one bone (the smallest character a file can hold: a skeleton
// needs two joints and a bone), a biped, a quadruped, and the three built-in characters. The
// biped and quadruped are made by the builder's own edits, so they follow its conventions.
// Every template made here has capsules along its bones: bones grown from it get theirs (C or
// the panel turns them off), so a first build is a body, not balls floating apart.

import type { CharacterDocument } from '../character.js';
import { BUILT_IN_CHARACTERS } from '../characters.js';
import { addJoint, moveJoint, setCapsules } from './edit.js';
import { markFeet, markFront, markHead } from './gait-marks.js';
import { setBlend } from './parts.js';

export const TEMPLATE_NAMES = ['one bone', 'biped', 'quadruped', 'penguin', 'barbapapa', 'noseguy'] as const;
export type TemplateName = (typeof TEMPLATE_NAMES)[number];

/** Two balls on one bone (no capsule): the root `hip` on the ground's side, `chest` above it. */
function oneBone(name: string): CharacterDocument {
  return {
    name,
    description: 'Built with the Skeg builder.',
    skeleton: {
      name,
      root: 'hip',
      joints: [
        { name: 'hip', position: [0, 0.5, 0] },
        { name: 'chest', position: [0, 0.75, 0] },
      ],
      bones: [['hip', 'chest']],
    },
    body: {
      iso: 0.5,
      cellSize: 0.025,
      groups: [{ name: 'body', color: '#7fb0e8' }],
      sources: [
        { kind: 'ball', bone: ['hip', 'chest'], center: [0, 0.5, 0], radius: 0.3, group: 'body' },
        { kind: 'ball', bone: ['hip', 'chest'], center: [0, 0.75, 0], radius: 0.28, group: 'body' },
      ],
    },
  };
}

/** One step of a template: grow `base` (mirrored when x ≠ 0) from `parent`; returns the first new name. */
type Grow = (parent: string, position: [number, number, number], radius: number, base: string) => string;

function grown(name: string, build: (grow: Grow, move: (joint: string, position: [number, number, number]) => void) => void): CharacterDocument {
  let doc = setCapsules(oneBone(name), true);
  build(
    (parent, position, radius, base) => {
      const added = addJoint(doc, parent, position, { radius, base });
      doc = added.doc;
      return added.names[0]!;
    },
    (joint, position) => (doc = moveJoint(doc, joint, position)),
  );
  return doc;
}

function biped(): CharacterDocument {
  let feet = '';
  let doc = grown('biped', (grow) => {
    grow('chest', [0, 0.98, 0], 0.3, 'head');
    grow('head1', [0, 0.95, 0.16], 0.1, 'nose');
    const knee = grow('hip', [0.11, 0.26, 0.02], 0.17, 'knee');
    feet = grow(knee, [0.11, 0.04, 0.05], 0.17, 'foot');
    const elbow = grow('chest', [0.26, 0.62, 0], 0.14, 'elbow');
    grow(elbow, [0.3, 0.44, 0.05], 0.13, 'hand');
  });
  doc = markFeet(doc, feet);
  doc = markHead(doc, 'head1');
  return markFront(doc, 'nose1');
}

function quadruped(): CharacterDocument {
  let hind = '';
  let doc = grown('quadruped', (grow, move) => {
    // The body lies along z: the hip behind, the chest in front, the head ahead and up.
    move('chest', [0, 0.52, 0.25]);
    move('hip', [0, 0.5, -0.28]);
    grow('chest', [0, 0.72, 0.42], 0.24, 'head');
    grow('head1', [0, 0.68, 0.58], 0.1, 'snout');
    grow('hip', [0, 0.58, -0.45], 0.1, 'tail');
    const hk = grow('hip', [0.13, 0.25, -0.28], 0.15, 'knee');
    hind = grow(hk, [0.13, 0.04, -0.24], 0.15, 'paw');
    const fk = grow('chest', [0.13, 0.26, 0.25], 0.15, 'elbow');
    grow(fk, [0.13, 0.04, 0.28], 0.14, 'hand');
  });
  doc = markFeet(doc, hind);
  doc = markHead(doc, 'head1');
  doc = markFront(doc, 'snout1');
  return setBlend(doc, 'tail1', 'own');
}

/** A template's document (a fresh copy each call). */
export function template(name: TemplateName): CharacterDocument {
  switch (name) {
    case 'one bone':
      return setCapsules(oneBone('built'), true);
    case 'biped':
      return biped();
    case 'quadruped':
      return quadruped();
    default:
      return structuredClone(BUILT_IN_CHARACTERS[name]);
  }
}
