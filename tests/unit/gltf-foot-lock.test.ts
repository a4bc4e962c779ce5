// Foot locking while an imported file's own clip plays, through the real WASM build and three.js
// AnimationMixer on files made by others: the foot slide during contacts, measured with and
// without "feet locked while playing".
import { beforeAll, describe, expect, it } from 'vitest';
import { Character } from '../../web/src/character.js';
import { importedCharacter } from '../../web/src/gltf/imported-character.js';
import { legChain } from '../../web/src/viewer/foot-lock.js';
import { SkinnedLook } from '../../web/src/viewer/skinned-look.js';
import { loadAsset } from '../support/gltf-assets.js';
import { loadSkeg } from '../support/wasm-node.js';

beforeAll(loadSkeg);

const FPS = Number(process.env.SKEG_FPS ?? 60);

/** Plays `clip` for `seconds` at 60 Hz; per contact (a foot down), the farthest it slid on the floor from where it landed (metres, horizontal). */
async function slides(file: string, clip: string, lock: boolean, seconds = 2, fps = 60): Promise<{ slides: number[]; travel: number; height: number }> {
  const imported = await loadAsset(file, { fitHeight: 1.2 });
  const { document } = importedCharacter(imported);
  const c = Character.fromJSON(document);
  const ys = document.skeleton.joints.map((j) => j.position[1]);
  const height = Math.max(...ys) - Math.min(...ys);
  const look = new SkinnedLook(imported, {});
  try {
    look.play(clip, c);
    look.setLockFeet(lock);
    const feet = look.footLocking!.feet;
    const start: ([number, number] | null)[] = feet.map(() => null);
    const far = feet.map(() => 0);
    const out: number[] = [];
    const hips0 = c.rig.jointPosition(look.clipRootName);
    for (let f = 0; f < seconds * fps; f++) {
      look.advance(c, 1 / fps);
      const down = look.footLocking!.contacts();
      feet.forEach((foot, i) => {
        const p = c.rig.jointPosition(foot.joint);
        if (!down[i]) {
          if (start[i]) out.push(far[i]!);
          start[i] = null;
          return;
        }
        if (!start[i]) {
          start[i] = [p[0], p[2]];
          far[i] = 0;
        }
        far[i] = Math.max(far[i]!, Math.hypot(p[0] - start[i]![0], p[2] - start[i]![1]));
      });
    }
    const hips = c.rig.jointPosition(look.clipRootName);
    return { slides: out, travel: Math.hypot(hips[0] - hips0[0], hips[2] - hips0[2]), height };
  } finally {
    look.dispose();
    c.dispose();
  }
}

describe('feet locked while playing', () => {
  it('RobotExpressive.glb: each leg locks with its own chain (shin and thigh)', async () => {
    const imported = await loadAsset('RobotExpressive.glb');
    const c = Character.fromJSON(importedCharacter(imported).document);
    expect(legChain(c.rig, 'Foot.L', 'Hips')).toBe(2);
    expect(legChain(c.rig, 'Foot.R', 'Hips')).toBe(2);
    c.dispose();
  });

  // Slides as shown (both files shown 1.2 m tall, as the viewer does), at most 2–3× the largest
  // measured locked slide (the log lines: 2.11, 0.14, 0.26, 6.70 mm; the gallop's at 1.8×), and the
  // number of contacts in 2 s.
  it.each([
    ['RobotExpressive.glb', 'Walking', 0.005, 4],
    ['RobotExpressive.glb', 'Running', 0.0003, 4],
    ['Fox.glb', 'Walk', 0.0007, 8],
    // A gallop: the hind feet land while the body still flies forward, so a leg cannot always hold its foot.
    ['Fox.glb', 'Run', 0.012, 4],
  ])('%s %s: the feet slide far less during contacts (at most %s m, %i contacts)', async (file, clip, most, contacts) => {
    const free = await slides(file, clip, false, 2, FPS);
    const locked = await slides(file, clip, true, 2, FPS);
    const mm = (v: number) => (v * 1000).toFixed(2);
    const max = (a: number[]) => Math.max(0, ...a);
    console.log(`${file} ${clip} (${mm(free.height)} mm tall as shown): ${free.slides.length} contacts; slide per contact free ${free.slides.map(mm).join(', ')} mm; locked ${locked.slides.map(mm).join(', ')} mm; in 2 s the body travelled ${mm(locked.travel)} mm locked, ${mm(free.travel)} mm free`);
    expect(free.slides).toHaveLength(contacts);
    expect(locked.slides).toHaveLength(contacts);
    expect(max(locked.slides)).toBeLessThan(0.02 * max(free.slides));
    expect(max(locked.slides)).toBeLessThan(most);
  });
});
