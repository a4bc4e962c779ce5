// The keyframes file: saved poses by joint name, for the command line and for keeping a
// timeline: {"keyframes": [{"hip": [0, 0.5, 0], "head": [0, 1.2, 0.1], …}, …], "secondsPerKeyframe": 1}.
// Every keyframe names every joint (metres, model space), so a file never half-applies.

/** A keyframes file read and checked against a skeleton. */
export interface KeyframesFile {
  /** Joint positions per keyframe, x, y, z per joint in the skeleton's joint order. */
  keyframes: Float32Array[];
  secondsPerKeyframe?: number;
}

/**
 * Reads `text` against a skeleton whose joints are `jointNames`.
 *
 * # Errors
 * An Error naming the keyframe and joint at fault: not JSON, no keyframes, a joint missing or
 * unknown, a coordinate that is not a finite number.
 */
export function parseKeyframesFile(text: string, jointNames: readonly string[]): KeyframesFile {
  let doc: unknown;
  try {
    doc = JSON.parse(text.replace(/^\uFEFF/, ''));
  } catch (e) {
    throw new Error(`not JSON: ${e instanceof Error ? e.message : String(e)}`);
  }
  const d = doc as { keyframes?: unknown; secondsPerKeyframe?: unknown };
  if (typeof doc !== 'object' || doc === null || !Array.isArray(d.keyframes) || d.keyframes.length === 0) {
    throw new Error('a keyframes file is {"keyframes": [{"joint": [x, y, z], …}, …]} with at least one keyframe');
  }
  const spk = d.secondsPerKeyframe;
  if (spk !== undefined && !(typeof spk === 'number' && spk > 0 && spk <= 600)) throw new Error(`secondsPerKeyframe must be a number in (0, 600], got ${JSON.stringify(spk)}`);
  const index = new Map(jointNames.map((n, i) => [n, i]));
  const keyframes = d.keyframes.map((k: unknown, i: number) => {
    if (typeof k !== 'object' || k === null || Array.isArray(k)) throw new Error(`keyframe ${i} must be an object of joint positions`);
    const out = new Float32Array(3 * jointNames.length);
    const seen = new Set<string>();
    for (const [name, p] of Object.entries(k)) {
      const j = index.get(name);
      if (j === undefined) throw new Error(`keyframe ${i} names joint '${name}', which the character does not have`);
      if (!Array.isArray(p) || p.length !== 3 || !p.every((c) => typeof c === 'number' && Number.isFinite(c))) throw new Error(`keyframe ${i}, joint '${name}': a position is [x, y, z], three finite numbers`);
      out.set(p as number[], 3 * j);
      seen.add(name);
    }
    const missing = jointNames.filter((n) => !seen.has(n));
    if (missing.length > 0) throw new Error(`keyframe ${i} lacks ${missing.length === 1 ? 'joint' : 'joints'} ${missing.slice(0, 5).map((n) => `'${n}'`).join(', ')}${missing.length > 5 ? ', …' : ''}`);
    return out;
  });
  return { keyframes, ...(spk === undefined ? {} : { secondsPerKeyframe: spk as number }) };
}

/** The keyframes file of saved poses (joint positions per keyframe, in `jointNames` order). */
export function keyframesFileText(keyframes: readonly ArrayLike<number>[], jointNames: readonly string[], secondsPerKeyframe?: number): string {
  const round = (v: number) => Math.round(v * 1e6) / 1e6;
  const doc = {
    keyframes: keyframes.map((k) => Object.fromEntries(jointNames.map((n, j) => [n, [round(k[3 * j]!), round(k[3 * j + 1]!), round(k[3 * j + 2]!)]]))),
    ...(secondsPerKeyframe === undefined ? {} : { secondsPerKeyframe }),
  };
  return `${JSON.stringify(doc, null, 1)}\n`;
}
