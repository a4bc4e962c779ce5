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

/** What a user is doing: the help is grouped by it (walk, pose, build, view, file and history). */
export type HelpTask = 'walk' | 'pose' | 'build' | 'view' | 'file';

/** The help's groups, in order, with their headings. */
export const HELP_TASKS: readonly { task: HelpTask; title: string }[] = [
  { task: 'walk', title: 'Walk' },
  { task: 'pose', title: 'Pose' },
  { task: 'build', title: 'Build' },
  { task: 'view', title: 'View and camera' },
  { task: 'file', title: 'Files, keyframes, undo' },
];

export interface KeyBinding {
  action: KeyAction;
  /** The help's group. */
  task: HelpTask;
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
  { action: 'step', task: 'walk', codes: ['Space'], label: 'Space', description: 'one walk step (presses during a step queue one more)', mode: 'walk' },
  { action: 'walk', task: 'walk', codes: ['KeyW', 'ArrowUp'], label: 'W / ↑ (hold)', description: 'walk continuously', mode: 'walk', hold: true },
  { action: 'turnLeft', task: 'walk', codes: ['KeyA', 'ArrowLeft'], label: 'A / ←', description: 'turn left 15°', mode: 'walk' },
  { action: 'turnRight', task: 'walk', codes: ['KeyD', 'ArrowRight'], label: 'D / →', description: 'turn right 15°', mode: 'walk' },
  { action: 'follow', task: 'view', codes: ['KeyF'], label: 'F', description: 'camera follows the character (on/off)' },
  { action: 'cameraFront', task: 'view', codes: ['Digit1'], label: '1', description: 'camera: front' },
  { action: 'cameraSide', task: 'view', codes: ['Digit2'], label: '2', description: 'camera: side' },
  { action: 'cameraTop', task: 'view', codes: ['Digit3'], label: '3', description: 'camera: above' },
  { action: 'zoomIn', task: 'view', codes: ['Equal', 'NumpadAdd'], label: '+', description: 'zoom in', repeat: true },
  { action: 'zoomOut', task: 'view', codes: ['Minus', 'NumpadSubtract'], label: '−', description: 'zoom out', repeat: true },
  { action: 'mode', task: 'view', codes: ['KeyM'], label: 'M', description: 'switch mode (walk → interactive → build → walk)' },
  { action: 'nextCharacter', task: 'view', codes: ['KeyN'], label: 'N', description: 'next character' },
  { action: 'body', task: 'view', codes: ['KeyB'], label: 'B', description: 'show the metaball body' },
  { action: 'skeleton', task: 'view', codes: ['KeyK'], label: 'K', description: 'show the skeleton' },
  { action: 'wireframe', task: 'view', codes: ['KeyX'], label: 'X', description: 'wireframe body' },
  { action: 'reset', task: 'pose', codes: ['KeyR'], label: 'R', description: 'reset the pose and the camera' },
  { action: 'record', task: 'file', codes: ['KeyV'], label: 'V', description: 'record a WebM video of the canvas (again: stop and download)' },
  { action: 'saveKeyframe', task: 'file', codes: ['KeyJ'], label: 'J', description: 'save the pose as a keyframe' },
  { action: 'playKeyframes', task: 'file', codes: ['KeyP'], label: 'P', description: 'play the keyframes (interpolated by IK)' },
  { action: 'exportAnimation', task: 'file', codes: ['KeyG'], label: 'G', description: 'export an animated, skinned .glb (the keyframes, else the walk, else the pose; an imported file with its pose)' },
  { action: 'deleteJoint', task: 'build', codes: ['Delete', 'Backspace'], label: 'Del / ⌫', description: 'delete the selected joint and everything below it', mode: 'build' },
  { action: 'ballSmaller', task: 'build', codes: ['BracketLeft'], label: '[', description: 'selected ball smaller', mode: 'build', repeat: true },
  { action: 'ballBigger', task: 'build', codes: ['BracketRight'], label: ']', description: 'selected ball bigger', mode: 'build', repeat: true },
  { action: 'mirror', task: 'build', codes: ['KeyL'], label: 'L', description: 'X-mirror on/off (edits on one side build the other, .L/.R)', mode: 'build' },
  { action: 'capsules', task: 'build', codes: ['KeyC'], label: 'C', description: 'capsules along the bones on/off', mode: 'build' },
  { action: 'markFeet', task: 'build', codes: ['KeyT'], label: 'T', description: 'mark the selected joint and its twin as the feet (for the walk)', mode: 'build' },
  { action: 'markHead', task: 'build', codes: ['KeyY'], label: 'Y', description: 'mark the selected joint as the head', mode: 'build' },
  { action: 'markFront', task: 'build', codes: ['KeyU'], label: 'U', description: 'mark the selected joint as the front (nose, beak)', mode: 'build' },
  { action: 'undo', task: 'file', codes: ['KeyZ'], label: 'Ctrl/⌘ + Z', description: 'undo the last edit (a drag, a root change, a reset, a keyframe, a build edit)', modifier: 'mod', repeat: true },
  { action: 'redo', task: 'file', codes: ['KeyZ'], label: 'Shift + Ctrl/⌘ + Z', description: 'redo', modifier: 'shift+mod', repeat: true },
  { action: 'redo', task: 'file', codes: ['KeyY'], label: 'Ctrl/⌘ + Y', description: 'redo', modifier: 'mod', repeat: true },
  { action: 'selectPrevious', task: 'pose', codes: ['BracketLeft'], label: '[', description: 'select the previous joint (keyboard posing)', mode: 'interactive' },
  { action: 'selectNext', task: 'pose', codes: ['BracketRight'], label: ']', description: 'select the next joint (keyboard posing)', mode: 'interactive' },
  { action: 'nudgeLeft', task: 'pose', codes: ['ArrowLeft'], label: '←', description: 'move the selected joint left (2 cm, in the screen plane)', mode: 'interactive', repeat: true },
  { action: 'nudgeRight', task: 'pose', codes: ['ArrowRight'], label: '→', description: 'move the selected joint right', mode: 'interactive', repeat: true },
  { action: 'nudgeUp', task: 'pose', codes: ['ArrowUp'], label: '↑', description: 'move the selected joint up', mode: 'interactive', repeat: true },
  { action: 'nudgeDown', task: 'pose', codes: ['ArrowDown'], label: '↓', description: 'move the selected joint down', mode: 'interactive', repeat: true },
  { action: 'nudgeFar', task: 'pose', codes: ['PageUp'], label: 'PageUp', description: 'move the selected joint away from the camera', mode: 'interactive', repeat: true },
  { action: 'nudgeNear', task: 'pose', codes: ['PageDown'], label: 'PageDown', description: 'move the selected joint towards the camera', mode: 'interactive', repeat: true },
  { action: 'pinSelected', task: 'pose', codes: ['Enter', 'NumpadEnter'], label: 'Enter', description: 'pin / unpin the selected joint', mode: 'interactive' },
  { action: 'deselect', task: 'pose', codes: ['Escape'], label: 'Esc', description: 'let go of the selected joint (the pose stays)', mode: 'interactive' },
  { action: 'help', task: 'view', codes: ['Slash', 'KeyH'], label: '? / H', description: 'show or hide this help' },
];

/** Mouse actions (for the help; handled by JointDrag and OrbitControls). */
export interface PointerHelp {
  label: string;
  description: string;
  /** The help's group. */
  task: HelpTask;
  mode?: KeyBinding['mode'];
  /** A finger's gesture (or the toolbar): first in the help on a touch screen. */
  touch?: boolean;
}

/** Pointer and touch actions (for the help; handled by JointDrag, OrbitControls and the toolbar). */
export const POINTER_HELP: PointerHelp[] = [
  { label: 'drag a joint', description: 'move it; the skeleton follows by IK', task: 'pose', mode: 'interactive' },
  { label: 'Shift + click a joint', description: 'pin / unpin it (pinned joints stay put)', task: 'pose', mode: 'interactive' },
  { label: 'Alt (or Ctrl) + click a joint', description: 'make it the root (fixed point)', task: 'pose', mode: 'interactive' },
  { label: 'drag out from a ball', description: 'grow a new joint (a bone); with mirror, two', task: 'build', mode: 'build' },
  { label: 'click a ball', description: 'select it (the panel\'s Build folder edits it)', task: 'build', mode: 'build' },
  { label: 'Shift + drag a ball', description: 'move it in the rest pose', task: 'build', mode: 'build' },
  { label: 'wheel over a ball, or drag the knob of the selected one', description: 'size it', task: 'build', mode: 'build' },
  { label: 'drag elsewhere', description: 'orbit the camera', task: 'view' },
  { label: 'right drag / wheel', description: 'pan / zoom', task: 'view' },
  { label: 'tap a joint', description: 'select it: the toolbar shows Pin and Root for it (tap empty space to let go)', task: 'pose', mode: 'interactive', touch: true },
  { label: 'drag a joint with a finger', description: 'move it; the skeleton follows by IK', task: 'pose', mode: 'interactive', touch: true },
  { label: 'long press a joint', description: 'its menu: pin / make root', task: 'pose', mode: 'interactive', touch: true },
  { label: 'one finger / pinch / two fingers', description: 'orbit / zoom / pan', task: 'view', touch: true },
  { label: 'toolbar', description: 'Pose (mode), Step, Go (walk), turn, Next (character), undo, redo, help: no keyboard needed', task: 'view', touch: true },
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

/** Input types that take no typed text: the viewer's keys still work while one has the focus. */
const NOT_TEXT = new Set(['button', 'checkbox', 'color', 'file', 'hidden', 'image', 'radio', 'range', 'reset', 'submit']);

/**
 * True when `target` takes typed text, so the viewer's keys leave it alone: an input of a text
 * type (text, number, search, …), a textarea, a select, or a contenteditable element. Anywhere
 * else (a button or checkbox a click left focused, the canvas, the page) the keys are the viewer's.
 * Duck-typed (no DOM classes): the key table is also imported where there is no DOM.
 */
export function typesText(target: EventTarget | null): boolean {
  const el = target as { tagName?: unknown; type?: unknown; isContentEditable?: unknown } | null;
  if (!el || typeof el.tagName !== 'string') return false;
  const tag = el.tagName.toUpperCase();
  if (tag === 'TEXTAREA' || tag === 'SELECT') return true;
  if (tag === 'INPUT') return !NOT_TEXT.has(String(el.type).toLowerCase());
  return el.isContentEditable === true;
}
