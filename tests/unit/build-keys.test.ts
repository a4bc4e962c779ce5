// The key table with the builder's keys: no key (with its modifier) means two things in one mode, every builder
// action is bound in build mode only, and the help (made from the table) lists them.
import { describe, expect, it } from 'vitest';
import { KEY_BINDINGS, POINTER_HELP } from '../../web/src/controls/keys.js';

const MODES = ['walk', 'interactive', 'build'] as const;

describe('the key table with build mode', () => {
  it.each(MODES)('binds each key to one action in %s mode', (mode) => {
    const seen = new Map<string, string>();
    for (const b of KEY_BINDINGS.filter((k) => k.mode === undefined || k.mode === mode)) {
      for (const code of b.codes) {
        // A key with Ctrl/Cmd (undo, redo) is another key than without it.
        const key = b.modifier ? `${b.modifier}+${code}` : code;
        expect(seen.get(key), `${key} is bound to ${seen.get(key)} and ${b.action}`).toBeUndefined();
        seen.set(key, b.action);
      }
    }
  });

  it("binds the builder's actions in build mode only, and says how to grow, select, move and size", () => {
    const build = KEY_BINDINGS.filter((b) => b.mode === 'build').map((b) => b.action);
    expect(build.sort()).toEqual(['ballBigger', 'ballSmaller', 'capsules', 'deleteJoint', 'markFeet', 'markFront', 'markHead', 'mirror']);
    expect(KEY_BINDINGS.find((b) => b.action === 'deleteJoint')!.codes).toEqual(['Delete', 'Backspace']);
    expect(POINTER_HELP.filter((p) => p.mode === 'build').map((p) => p.label)).toEqual(['drag out from a ball', 'click a ball', 'Shift + drag a ball', 'wheel over a ball, or drag the knob of the selected one']);
  });
});
