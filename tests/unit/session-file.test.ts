// The session file, share links and autosave (web/src/session/) in Node: a state survives the
// JSON and the link bit for bit; broken links and corrupt or foreign entries give messages;
// autosave keeps nothing for a built-in at rest. Node has CompressionStream, as browsers do.
import { describe, expect, it, onTestFinished, vi } from 'vitest';
import { BUILT_IN_CHARACTERS } from '../../web/src/characters.js';
import type { SessionState } from '../../web/src/session/history.js';
import { sessionFromJson, sessionToJson } from '../../web/src/session/session-file.js';
import { readShared, shareLink, sharedPayload, MAX_LINK_CHARS } from '../../web/src/session/share.js';
import { Autosave, isPristine } from '../../web/src/session/autosave.js';

const PENGUIN = JSON.stringify(BUILT_IN_CHARACTERS.penguin);
const BONES = BUILT_IN_CHARACTERS.penguin.skeleton.bones.length;

function posed(document = PENGUIN): SessionState {
  const rotations = new Float32Array(4 * BONES);
  for (let b = 0; b < BONES; b++) {
    // Unit quaternions rounded to f32, as a rig gives them.
    const a = 0.1 * b + Math.PI / 7;
    rotations.set([Math.sin(a) * 0.6, Math.sin(a) * 0.8, 0, Math.cos(a)], 4 * b);
  }
  return { document, pose: { root: 'belly', rootPosition: [Math.fround(0.1234567), Math.fround(0.5), Math.fround(-1 / 3)], rotations }, keyframes: [Float32Array.from({ length: 3 * 17 }, (_, i) => Math.fround(i / 7))] };
}

function rest(): SessionState {
  const doc = BUILT_IN_CHARACTERS.penguin;
  const root = doc.skeleton.root ?? doc.skeleton.joints[0]!.name;
  const p = doc.skeleton.joints.find((j) => j.name === root)!.position;
  const rotations = new Float32Array(4 * BONES);
  for (let b = 0; b < BONES; b++) rotations[4 * b + 3] = 1;
  return { document: PENGUIN, pose: { root, rootPosition: [Math.fround(p[0]!), Math.fround(p[1]!), Math.fround(p[2]!)], rotations }, keyframes: [] };
}

/** A Storage in memory. */
function memoryStorage(): Storage {
  const m = new Map<string, string>();
  return {
    get length() { return m.size; },
    clear: () => m.clear(),
    getItem: (k) => m.get(k) ?? null,
    key: (i) => [...m.keys()][i] ?? null,
    removeItem: (k) => void m.delete(k),
    setItem: (k, v) => void m.set(k, String(v)),
  };
}

describe('session file', () => {
  it('reads back what it wrote, bit for bit', () => {
    const s = posed();
    const back = sessionFromJson(sessionToJson(s));
    expect(back.document).toBe(s.document);
    expect(back.pose.root).toBe('belly');
    expect(back.pose.rootPosition).toEqual(s.pose.rootPosition);
    expect(Array.from(back.pose.rotations)).toEqual(Array.from(s.pose.rotations));
    expect(Array.from(back.keyframes[0]!)).toEqual(Array.from(s.keyframes[0]!));
  });

  it('says what is wrong with a foreign or damaged file', () => {
    const good = JSON.parse(sessionToJson(posed())) as Record<string, unknown>;
    const bad = (patch: Record<string, unknown>) => JSON.stringify({ ...good, ...patch });
    expect(() => sessionFromJson('{"format": "skeg-session", "ver')).toThrow('it is not JSON');
    expect(() => sessionFromJson('[1, 2]')).toThrow('it is not a Skeg session');
    expect(() => sessionFromJson(bad({ version: 2 }))).toThrow('version 2; this page reads version 1');
    expect(() => sessionFromJson(bad({ character: 'penguin' }))).toThrow('it has no character');
    expect(() => sessionFromJson(bad({ pose: { root: 'belly', rootPosition: [0, 0], rotations: [] } }))).toThrow('pose.rootPosition must be a list of finite numbers (3 per item)');
    expect(() => sessionFromJson(bad({ pose: { root: 'belly', rootPosition: [0, 0, 0], rotations: [0, 0, 1] } }))).toThrow('pose.rotations must be a list of finite numbers (4 per item)');
    expect(() => sessionFromJson(bad({ keyframes: [[0, 'x', 0]] }))).toThrow('keyframe 1 must be a list');
  });
});

describe('share links', () => {
  it('carry the character and pose (no keyframes) through the hash, compressed, and back', async () => {
    const s = posed();
    const link = await shareLink(s, 'http://127.0.0.1:5173/app/?mode=interactive#old');
    if (!('url' in link)) throw new Error('the penguin should fit in a link');
    expect(link.url).toMatch(/^http:\/\/127\.0\.0\.1:5173\/app\/\?mode=interactive#s=[A-Za-z0-9_-]+$/);
    // Compressed: well under the JSON's length.
    console.log(`penguin link: ${link.url.length} characters for ${sessionToJson(s, { keyframes: false }).length} characters of JSON`);
    expect(link.url.length).toBeLessThan(sessionToJson(s, { keyframes: false }).length / 2);
    const back = await readShared(sharedPayload(new URL(link.url).hash)!);
    expect(back.document).toBe(s.document);
    expect(Array.from(back.pose.rotations)).toEqual(Array.from(s.pose.rotations));
    expect(back.pose.rootPosition).toEqual(s.pose.rootPosition);
    expect(back.keyframes).toEqual([]);
  });

  it('are not made past the size limit', async () => {
    // 12 000 characters that do not compress (a linear congruential sequence).
    let noise = '';
    for (let i = 0, x = 1; i < 12_000; i++) noise += String.fromCharCode(35 + ((x = (x * 1103515245 + 12345) % 2 ** 31) >> 16) % 56);
    const big = posed(JSON.stringify({ ...BUILT_IN_CHARACTERS.penguin, description: noise }));
    const link = await shareLink(big, 'http://127.0.0.1/');
    expect('tooLong' in link && link.tooLong > MAX_LINK_CHARS).toBe(true);
  });

  it('say what is wrong with a broken link', async () => {
    const link = (await shareLink(posed(), 'http://h/')) as { url: string };
    const payload = sharedPayload(new URL(link.url).hash)!;
    expect(sharedPayload('#x=1')).toBeNull();
    await expect(readShared('not*base64')).rejects.toThrow('characters that base64url does not use');
    await expect(readShared(payload.slice(0, 100))).rejects.toThrow('cut short or damaged');
    await expect(readShared('AAAA')).rejects.toThrow(/cut short or damaged|not JSON/);
  });
});

describe('autosave', () => {
  it('writes after the delay, reads back, and keeps nothing for a built-in at rest', () => {
    vi.useFakeTimers();
    onTestFinished(() => void vi.useRealTimers());
    const storage = memoryStorage();
    const save = new Autosave({ storage, delay: 10 });
    let state: SessionState = posed();
    save.schedule(() => state);
    // Written once the delay has passed, not before.
    vi.advanceTimersByTime(9);
    expect(storage.getItem('skeg.session')).toBeNull();
    vi.advanceTimersByTime(1);
    expect(storage.getItem('skeg.session')).not.toBeNull();
    const read = save.load();
    expect(read && 'state' in read && Array.from(read.state.pose.rotations)).toEqual(Array.from(state.pose.rotations));
    expect(isPristine(rest())).toBe(true);
    expect(isPristine(posed())).toBe(false);
    state = rest();
    save.schedule(() => state);
    save.flush();
    expect(storage.getItem('skeg.session')).toBeNull();
    expect(save.load()).toBeNull();
  });

  it('ignores a corrupt or foreign entry with a message', () => {
    const storage = memoryStorage();
    const save = new Autosave({ storage });
    storage.setItem('skeg.session', '{"format": "skeg-session", "version": 1, "charac');
    expect(save.load()).toEqual({ error: 'the saved session was ignored: it is not JSON' });
    storage.setItem('skeg.session', '{"todo": ["milk"]}');
    expect(save.load()).toEqual({ error: 'the saved session was ignored: it is not a Skeg session (no "format": "skeg-session")' });
  });

  it('reports a full storage once, without throwing', () => {
    const storage = memoryStorage();
    storage.setItem = () => {
      throw new Error('QuotaExceededError');
    };
    const messages: string[] = [];
    const save = new Autosave({ storage, onError: (m) => messages.push(m) });
    for (let i = 0; i < 3; i++) {
      save.schedule(() => posed());
      save.flush();
    }
    expect(messages).toEqual(['autosave failed: QuotaExceededError']);
  });
});
