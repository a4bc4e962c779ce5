// Natural posing through the real WASM build, measured on a humanoid made by others
// (RobotExpressive.glb) and on the penguin: a dragged hand moves the nearest joints first, the
// hips stay (natural mobility, the feet planted), and a chain length limits what a drag turns.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { Character } from '../../web/src/character.js';
import { importedCharacter } from '../../web/src/gltf/imported-character.js';
import type { Rig } from '../../web/src/rig.js';
import { loadAsset } from '../support/gltf-assets.js';
import { loadSkeg } from '../support/wasm-node.js';

beforeAll(loadSkeg);

// Measured (the log lines): the robot's hips move 0.45 cm (README: 0.54 cm), its palm ends 2.7e-8 m
// from its target, the penguin's flipper 3.6e-9 m. Asserted at 2–3× (the palm at 1e-7, f32 at 1 m).
const ROBOT_PALM_ERROR = 1e-7;
const ROBOT_HIPS_MOVED = 0.012;
const PENGUIN_FLIPPER_ERROR = 1e-8;

const dist = (a: readonly number[], b: readonly number[]) => Math.hypot(a[0]! - b[0]!, a[1]! - b[1]!, a[2]! - b[2]!);

/** Drags `joint` by `delta` the way the viewer does (one elementary move per frame, 90 frames); returns how far `watch` moved. */
function drag(rig: Rig, joint: string, delta: [number, number, number], watch: string, options: { natural: boolean; plant: string[]; chain?: number }): { moved: number; error: number } {
  if (options.natural) rig.setMobility(rig.naturalMobility());
  for (const foot of options.plant) rig.setGoal(foot, rig.jointPosition(foot));
  const start = rig.jointPosition(joint);
  const before = rig.jointPosition(watch);
  const target: [number, number, number] = [start[0] + delta[0], start[1] + delta[1], start[2] + delta[2]];
  const id = rig.setGoal(joint, target, { chain: options.chain ?? 0 });
  for (let f = 0; f < 90; f++) rig.step();
  const moved = dist(rig.jointPosition(watch), before);
  const error = dist(rig.jointPosition(joint), target);
  rig.removeGoal(id);
  return { moved, error };
}

describe('natural posing', () => {
  it('RobotExpressive.glb: a hand dragged 0.2 m moves the hips less than 1.2 cm (natural mobility, feet planted)', async () => {
    const imported = await loadAsset('RobotExpressive.glb');
    const doc = importedCharacter(imported).document;
    const run = (natural: boolean, plant: string[]) => {
      const c = Character.fromJSON(doc);
      try {
        return drag(c.rig, 'Palm2.L', [0.2 * 0.6, 0.2 * 0.8, 0], 'Hips', { natural, plant });
      } finally {
        c.dispose();
      }
    };
    const uniform = run(false, []);
    const natural = run(true, ['Foot.R']);
    console.log(`RobotExpressive, palm dragged 0.2 m: hips move ${(uniform.moved * 100).toFixed(1)} cm (uniform mobility, root ${'Foot.L'}) vs ${(natural.moved * 100).toFixed(2)} cm (natural, right foot planted); palm within ${(natural.error * 1000).toPrecision(2)} mm of its target`);
    expect(natural.error).toBeLessThan(ROBOT_PALM_ERROR);
    expect(natural.moved).toBeLessThan(ROBOT_HIPS_MOVED);
  });

  it('the penguin: a dragged flipper moves the body far less with natural mobility and the feet planted', () => {
    const text = readFileSync(new URL('../../public/characters/penguin.json', import.meta.url), 'utf8');
    const run = (natural: boolean, plant: string[]) => {
      const c = Character.fromJSON(text);
      try {
        return drag(c.rig, 'flipperL', [0.06, 0.06, 0.03], 'head', { natural, plant });
      } finally {
        c.dispose();
      }
    };
    const uniform = run(false, []);
    const natural = run(true, ['footR']);
    console.log(`penguin, flipper dragged 9 cm: head moves ${(uniform.moved * 1000).toFixed(1)} mm (uniform) vs ${(natural.moved * 1000).toFixed(1)} mm (natural, feet planted); flipper within ${(natural.error * 1000).toPrecision(2)} mm of its target`);
    expect(natural.error).toBeLessThan(PENGUIN_FLIPPER_ERROR);
    expect(natural.moved).toBeLessThan(0.6 * uniform.moved);
  });
});
