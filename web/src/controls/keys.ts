// Every key and mouse action of the viewer, in one table: the keyboard handler dispatches from
// it and the help overlay is generated from it, so the two never disagree.

export type KeyAction =
  | 'step' | 'walk' | 'turnLeft' | 'turnRight' | 'follow' | 'cameraFront' | 'cameraSide' | 'cameraTop'
  | 'zoomIn' | 'zoomOut' | 'mode' | 'nextCharacter' | 'body' | 'skeleton' | 'wireframe' | 'reset' | 'help'
  | 'record' | 'saveKeyframe' | 'playKeyframes' | 'exportAnimation'
  | 'deleteJoint' | 'mirror' | 'capsules' | 'ballSmaller' | 'ballBigger' | 'markFeet' | 'markHead' | 'markFront'
  | 'undo' | 'redo'

  | 'selectPrevious' | 'selectNext' | 'nudgeLeft' | 'nudgeRight' | 'nudgeUp' | 'nudgeDown' | 'nudgeNear' | 'nudgeFar'
  | 'pinSelected' | 'deselect';

export interface KeyBinding {
  action: KeyAction;
  /** `KeyboardEvent.code` values. */
  codes: string[];
  /** How the help shows it. */
  label: string;
  description: string;
  /** Only in this mode (all when absent). */
  mode?: 'walk' | 'interactive' | 'build';
  /** Held: the action starts on keydown and stops on keyup. */
  hold?: boolean;
  /** Acts again on the keyboard's auto-repeat while held (others act once per press). */
  repeat?: boolean;
  /** Only with Ctrl or Cmd held ('mod'), or with Shift too ('shift+mod'); plain keys never match then. */
  modifier?: 'mod' | 'shift+mod';
}

export const KEY_BINDINGS: KeyBinding[] = [
  { action: 'step', codes: ['Space'], label: 'Space', description: 'one walk step (presses during a step queue one more)', mode: 'walk' },
  { action: 'walk', codes: ['KeyW', 'ArrowUp'], label: 'W / ↑ (hold)', description: 'walk continuously', mode: 'walk', hold: true },
  { action: 'turnLeft', codes: ['KeyA', 'ArrowLeft'], label: 'A / ←', description: 'turn left 15°', mode: 'walk' },
  { action: 'turnRight', codes: ['KeyD', 'ArrowRight'], label: 'D / →', description: 'turn right 15°', mode: 'walk' },
  { action: 'follow', codes: ['KeyF'], label: 'F', description: 'camera follows the character (on/off)' },
  { action: 'cameraFront', codes: ['Digit1'], label: '1', description: 'camera: front' },
  { action: 'cameraSide', codes: ['Digit2'], label: '2', description: 'camera: side' },
  { action: 'cameraTop', codes: ['Digit3'], label: '3', description: 'camera: above' },
  { action: 'zoomIn', codes: ['Equal', 'NumpadAdd'], label: '+', description: 'zoom in', repeat: true },
  { action: 'zoomOut', codes: ['Minus', 'NumpadSubtract'], label: '−', description: 'zoom out', repeat: true },
  { action: 'mode', codes: ['KeyM'], label: 'M', description: 'switch mode (walk → interactive → build → walk)' },
  { action: 'nextCharacter', codes: ['KeyN'], label: 'N', description: 'next character' },
  { action: 'body', codes: ['KeyB'], label: 'B', description: 'show the metaball body' },
  { action: 'skeleton', codes: ['KeyK'], label: 'K', description: 'show the skeleton' },
  { action: 'wireframe', codes: ['KeyX'], label: 'X', description: 'wireframe body' },
  { action: 'reset', codes: ['KeyR'], label: 'R', description: 'reset the pose and the camera' },
  { action: 'record', codes: ['KeyV'], label: 'V', description: 'record a WebM video of the canvas (again: stop and download)' },
  { action: 'saveKeyframe', codes: ['KeyJ'], label: 'J', description: 'save the pose as a keyframe' },
  { action: 'playKeyframes', codes: ['KeyP'], label: 'P', description: 'play the keyframes (interpolated by IK)' },
  { action: 'exportAnimation', codes: ['KeyG'], label: 'G', description: 'export an animated, skinned .glb (the keyframes, else the walk, else the pose; an imported file with its pose)' },
  { action: 'deleteJoint', codes: ['Delete', 'Backspace'], label: 'Del / ⌫', description: 'delete the selected joint and everything below it', mode: 'build' },
  { action: 'ballSmaller', codes: ['BracketLeft'], label: '[', description: 'selected ball smaller', mode: 'build', repeat: true },
  { action: 'ballBigger', codes: ['BracketRight'], label: ']', description: 'selected ball bigger', mode: 'build', repeat: true },
  { action: 'mirror', codes: ['KeyL'], label: 'L', description: 'X-mirror on/off (edits on one side build the other, .L/.R)', mode: 'build' },
  { action: 'capsules', codes: ['KeyC'], label: 'C', description: 'capsules along the bones on/off', mode: 'build' },
  { action: 'markFeet', codes: ['KeyT'], label: 'T', description: 'mark the selected joint and its twin as the feet (for the walk)', mode: 'build' },
  { action: 'markHead', codes: ['KeyY'], label: 'Y', description: 'mark the selected joint as the head', mode: 'build' },
  { action: 'markFront', codes: ['KeyU'], label: 'U', description: 'mark the selected joint as the front (nose, beak)', mode: 'build' },
  { action: 'undo', codes: ['KeyZ'], label: 'Ctrl/⌘ + Z', description: 'undo the last edit (a drag, a root change, a reset, a keyframe, a build edit)', modifier: 'mod', repeat: true },
  { action: 'redo', codes: ['KeyZ'], label: 'Shift + Ctrl/⌘ + Z', description: 'redo', modifier: 'shift+mod', repeat: true },
  { action: 'redo', codes: ['KeyY'], label: 'Ctrl/⌘ + Y', description: 'redo', modifier: 'mod', repeat: true },
  { action: 'selectPrevious', codes: ['BracketLeft'], label: '[', description: 'select the previous joint (keyboard posing)', mode: 'interactive' },
  { action: 'selectNext', codes: ['BracketRight'], label: ']', description: 'select the next joint (keyboard posing)', mode: 'interactive' },
  { action: 'nudgeLeft', codes: ['ArrowLeft'], label: '←', description: 'move the selected joint left (2 cm, in the screen plane)', mode: 'interactive', repeat: true },
  { action: 'nudgeRight', codes: ['ArrowRight'], label: '→', description: 'move the selected joint right', mode: 'interactive', repeat: true },
  { action: 'nudgeUp', codes: ['ArrowUp'], label: '↑', description: 'move the selected joint up', mode: 'interactive', repeat: true },
  { action: 'nudgeDown', codes: ['ArrowDown'], label: '↓', description: 'move the selected joint down', mode: 'interactive', repeat: true },
  { action: 'nudgeFar', codes: ['PageUp'], label: 'PageUp', description: 'move the selected joint away from the camera', mode: 'interactive', repeat: true },
  { action: 'nudgeNear', codes: ['PageDown'], label: 'PageDown', description: 'move the selected joint towards the camera', mode: 'interactive', repeat: true },
  { action: 'pinSelected', codes: ['Enter', 'NumpadEnter'], label: 'Enter', description: 'pin / unpin the selected joint', mode: 'interactive' },
  { action: 'deselect', codes: ['Escape'], label: 'Esc', description: 'let go of the selected joint (the pose stays)', mode: 'interactive' },
  { action: 'help', codes: ['Slash', 'KeyH'], label: '? / H', description: 'show or hide this help' },
];

/** Mouse actions (for the help; handled by JointDrag and OrbitControls). */
export const POINTER_HELP: { label: string; description: string; mode?: KeyBinding['mode'] }[] = [
  { label: 'drag a joint', description: 'move it; the skeleton follows by IK', mode: 'interactive' },
  { label: 'Shift + click a joint', description: 'pin / unpin it (pinned joints stay put)', mode: 'interactive' },
  { label: 'Alt (or Ctrl) + click a joint', description: 'make it the root (fixed point)', mode: 'interactive' },
  { label: 'drag out from a ball', description: 'grow a new joint (a bone); with mirror, two', mode: 'build' },
  { label: 'click a ball', description: 'select it (the panel\'s Build folder edits it)', mode: 'build' },
  { label: 'Shift + drag a ball', description: 'move it in the rest pose', mode: 'build' },
  { label: 'wheel over a ball, or drag the knob of the selected one', description: 'size it', mode: 'build' },
  { label: 'drag elsewhere', description: 'orbit the camera' },
  { label: 'right drag / wheel', description: 'pan / zoom' },
  { label: 'touch: long press a joint', description: 'its menu: pin / make root', mode: 'interactive' },
  { label: 'touch: one finger / pinch / two fingers', description: 'orbit (or drag a joint) / zoom / pan' },
  { label: 'toolbar', description: 'mode, step, walk, turn, character, help without a keyboard' },
];

/**
 * Bindings by modifier and code (`KeyR`, `mod:KeyZ`, `shift+mod:KeyZ`). A code may be bound once
 * per mode (the arrows walk in walk mode and move a joint in interactive mode), so each keeps
 * its bindings in table order.
 */
const byCode = new Map<string, KeyBinding[]>();
for (const b of KEY_BINDINGS) {
  for (const c of b.codes) {
    const key = b.modifier ? `${b.modifier}:${c}` : c;
    byCode.set(key, [...(byCode.get(key) ?? []), b]);
  }
}

/**
 * The binding of a key event in `mode` (any mode's first when absent), if any: with Ctrl or Cmd
 * held only a binding of that modifier (Shift decides between 'mod' and 'shift+mod'); with Alt
 * held, none.
 */
export function bindingFor(
  e: Pick<KeyboardEvent, 'code' | 'ctrlKey' | 'metaKey' | 'altKey' | 'shiftKey'>,
  mode?: KeyBinding['mode'],
): KeyBinding | undefined {
  if (e.altKey) return undefined;
  const bindings = byCode.get(e.ctrlKey || e.metaKey ? `${e.shiftKey ? 'shift+mod' : 'mod'}:${e.code}` : e.code);
  if (!bindings) return undefined;
  return mode === undefined ? bindings[0] : bindings.find((b) => !b.mode || b.mode === mode);
}
