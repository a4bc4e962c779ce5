// The whole foot keeps to the ground while an imported humanoid walks: the joints below each
// foot (RobotExpressive's toe tips, Foot.L_end and Foot.R_end) never sink under their rest height and stand
// where the foot's rest shape puts them after every step, through the real WASM build. Before,
// only the ankles had goals: the toe bones turned with the legs and sank 7–25 mm while the
// ankles stayed on their rails.
import { beforeAll, describe, expect, it } from 'vitest';
import { Character } from '../../web/src/character.js';
import { humanoidGait, mapHumanoid } from '../../web/src/gltf/humanoid.js';
import { skeletonTree } from '../../web/src/skeleton-tree.js';
import { loadAsset } from '../support/gltf-assets.js';
import { loadSkeg } from '../support/wasm-node.js';

beforeAll(loadSkeg);

/** Every joint below `foot` when the skeleton hangs from `root`. */
function below(bones: readonly (readonly [string, string])[], root: string, foot: string): string[] {
  const tree = skeletonTree(bones, root);
  return tree.order.filter((j) => {
    for (let p = tree.parent.get(j); p !== undefined; p = tree.parent.get(p)) if (p === foot) return true;
    return false;
  });
}

describe('RobotExpressive.glb walking: the toes keep to the ground', () => {
  it('4 steps at 60 fps: no toe joint sinks below its rest height; after each step the foot stands in its rest shape', async () => {
    const { rig } = await loadAsset('RobotExpressive.glb');
    const map = mapHumanoid(rig.skeleton);
    const gait = humanoidGait(rig.skeleton, map);
    const c = Character.fromJSON({ name: 'robot', skeleton: rig.skeleton, body: { sources: [] }, gait });
    const root = rig.skeleton.root ?? c.rig.root;
    const feet = [map.leftFoot!, map.rightFoot!];
    const toes = feet.map((f) => below(rig.skeleton.bones, root, f));
    expect(toes).toEqual([['Foot.L_end'], ['Foot.R_end']]); // the toe tip below each ankle
    const at = (n: string) => c.rig.jointPosition(n);
    // The rest shape of each foot: its toes' offsets from the ankle (the robot faces +z: no turn).
    const rest = toes.map((list, k) => list.map((t) => at(t).map((x, i) => x - at(feet[k]!)[i]!)));
    const restY = toes.map((list) => list.map((t) => at(t)[1]));
    let sink = 0;
    let shape = 0;
    for (let n = 1; n <= 4; n++) {
      c.walk();
      for (let f = 0; f < 600 && c.state()!.steps < n; f++) {
        c.tick(1 / 60);
        toes.forEach((list, k) => list.forEach((t, i) => (sink = Math.max(sink, restY[k]![i]! - at(t)[1]))));
      }
      expect(c.state()!.steps).toBe(n);
      toes.forEach((list, k) => list.forEach((t, i) => {
        const p = at(t);
        const a = at(feet[k]!);
        shape = Math.max(shape, Math.hypot(...[0, 1, 2].map((x) => p[x]! - a[x]! - rest[k]![i]![x]!) as [number, number, number]));
      }));
    }
    console.log(`RobotExpressive, 4 steps: toes sank at most ${(sink * 1000).toFixed(3)} mm below their rest height; after each step within ${(shape * 1000).toFixed(4)} mm of the foot's rest shape; rails ${(c.state()!.maxRailError * 1000).toFixed(5)} mm`);
    // Measured: 0.001 mm (11.7 mm before), 0.0001 mm (83.6 mm before: the toe tips turned with the legs).
    expect(sink).toBeLessThan(3e-6);
    expect(shape).toBeLessThan(3e-7);
    expect(c.state()!.maxRailError).toBeLessThan(6e-8);
    c.dispose();
  });
});
