// Type test of <skeg-viewer>'s public types: typed events through the HTMLElementEventMap
// augmentation, the reflected properties and undo / redo. Compiled (never run) by the repository's
// `tsc --noEmit` and by tests/unit/element-types.test.ts; each `@ts-expect-error` line must be an
// error, so a missing or loosened (any) augmentation fails the compile.
import type { SkegViewerElement } from '../../web/src/element.js';

declare const el: SkegViewerElement;

// Events: the detail is typed by the event's name, on the element and on any element above it.
el.addEventListener('skeg-step', (e) => {
  const steps: number = e.detail.steps;
  return steps;
});
// @ts-expect-error a step's detail has no joint
el.addEventListener('skeg-step', (e) => e.detail.joint);
el.addEventListener('skeg-drag', (e) => e.detail.target[2].toFixed(3) + e.detail.joint);
// @ts-expect-error a drag target is three numbers
el.addEventListener('skeg-drag', (e) => e.detail.target[3]);
el.addEventListener('skeg-drag-start', (e) => e.detail.joint.toUpperCase());
el.addEventListener('skeg-drag-end', (e) => e.detail.joint.toUpperCase());
// @ts-expect-error steps is a number, not a string
el.addEventListener('skeg-step', (e) => e.detail.steps.toUpperCase());
el.addEventListener('skeg-error', (e) => e.detail.message.length);
el.addEventListener('skeg-ready', (e) => e.detail.character.length);
document.querySelector('skeg-viewer')?.addEventListener('skeg-step', (e) => e.detail.steps + 1);
document.body.addEventListener('skeg-error', (e) => e.detail.message);
// Ordinary events keep their own types.
el.addEventListener('click', (e) => e.clientX);

// Reflected attributes.
const mode: 'walk' | 'interactive' | 'build' = el.mode;
el.mode = 'interactive';
// @ts-expect-error not a mode
el.mode = 'fly';
const name: string = el.characterName;
el.src = 'robot.glb';
el.resolution = 32;
el.resolution = null;
// @ts-expect-error resolution is a number (or null)
el.resolution = '32';
el.autoWalk = true;
el.autoplay = false;
el.controls = false;
el.background = '#fff';
el.alt = 'A penguin';
// Undo and redo: methods that say whether there was a step, and read-only flags.
const undone: boolean = el.undo();
const redone: boolean = el.redo();
const can: boolean = el.canUndo || el.canRedo;
// @ts-expect-error canUndo is read-only
el.canUndo = true;
// @ts-expect-error undo takes no steps count
el.undo(3);
export const used = [mode, name, undone, redone, can];
