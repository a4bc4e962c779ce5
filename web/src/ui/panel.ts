// The settings panel (lil-gui): character, mode, body resolution / iso / kernel, what to show,
// solver steps and damping; when given, the File (record, export, import) and Keyframes
// folders. Changes go to the viewer and, through `onChange`, to the URL.

import GUI from 'lil-gui';
import { CHARACTER_NAMES, isBuiltIn } from '../characters.js';
import { mappingFolder } from './mapping-folder.js';
import type { ViewerSettings } from '../viewer/settings.js';
import type { Viewer } from '../viewer/viewer.js';
import { addBuildFolder } from './build-panel.js';

export interface PanelOptions {
  container?: HTMLElement;
  character: string;
  onCharacter(name: string): void;
  onChange(settings: ViewerSettings): void;
  onHelp?(): void;
  /** Buttons of the "File" folder (absent: no folder). */
  file?: PanelFileActions;
  /** Buttons of the "Keyframes" folder (absent: no folder). */
  keyframes?: PanelKeyframeActions;
}

export interface PanelFileActions {
  /** Starts or stops recording the canvas. */
  record(): void;
  exportGlb(): void;
  /** An animated, skinned .glb (keyframes, walk or pose). */
  exportAnimation(): void;
  /** The last 10 s of motion as an animated .glb. */
  exportRecording(): void;
  /** `exportAnimation` as a compact .glb (quantised). */
  exportAnimationCompact?(): void;
  exportSkeleton(): void;
  exportCharacter(): void;
  /** Opens the file picker. */
  importFile(): void;
  /** The character and pose as a link (a file when too big). */
  share?(): void;
  /** Forgets the autosave: back to a built-in character. */
  startOver?(): void;
}

export interface PanelKeyframeActions {
  save(): void;
  play(): void;
  clear(): void;
  /** Keyframes saved so far (shown, polled). */
  count(): number;
}

/** A lil-gui panel bound to `viewer.settings`; call `refresh()` after outside changes. */
export function createPanel(viewer: Viewer, options: PanelOptions): { gui: GUI; refresh(): void; setCharacter(name: string): void; setClips(names: readonly string[]): void } {
  const gui = new GUI({ title: 'Skeg', container: options.container, width: 250 });
  // lil-gui keeps key events from a focused controller: let go of the button, so Ctrl+Z works next.
  const historyAct = (action: 'undo' | 'redo') => {
    viewer.act(action);
    if (document.activeElement instanceof HTMLElement && gui.domElement.contains(document.activeElement)) document.activeElement.blur();
  };
  const model = { ...viewer.settings, character: options.character, cellMm: viewer.settings.cellSize * 1000, step: () => viewer.act('step'), reset: () => viewer.act('reset'), help: () => options.onHelp?.(), undo: () => historyAct('undo'), redo: () => historyAct('redo') };
  const push = (patch: Partial<ViewerSettings>) => {
    viewer.applySettings(patch);
    options.onChange(viewer.settings);
  };
  // The built-ins, and the loaded character's own name when it is none of them (a file, a build).
  const characterList = gui.add(model, 'character', [...CHARACTER_NAMES]).name('character').onChange((v: string) => {
    if (isBuiltIn(v)) options.onCharacter(v);
  });
  gui.add(model, 'mode', { walk: 'walk', interactive: 'interactive', build: 'build' }).name('mode').onChange((v: ViewerSettings['mode']) => push({ mode: v }));
  const build = addBuildFolder(gui, viewer);
  const body = gui.addFolder('Body');
  body.add(model, 'showBody').name('show body').onChange((v: boolean) => push({ showBody: v }));
  body.add(model, 'wireframe').onChange((v: boolean) => push({ wireframe: v }));
  body.add(model, 'cellMm', 0, 60, 1).name('cell size (mm, 0 = file)').onFinishChange((v: number) => push({ cellSize: v / 1000 }));
  body.add(model, 'iso', 0.1, 0.9, 0.01).name('iso value').onFinishChange((v: number) => push({ iso: v }));
  body.add(model, 'kernel', { 'from the file': 'file', 'polynomial (1 − r²/R²)³': 'polynomial', 'seed 1/r² (cut off)': 'inverseSquare' }).onChange((v: ViewerSettings['kernel']) => push({ kernel: v }));
  const skel = gui.addFolder('Skeleton and solver');
  skel.add(model, 'showSkeleton').name('show skeleton').onChange((v: boolean) => push({ showSkeleton: v }));
  skel.add(model, 'solverSteps', 1, 30, 1).name('IK steps / frame').onChange((v: number) => push({ solverSteps: v }));
  skel.add(model, 'damping', 0.01, 2, 0.01).name('damping gain').onFinishChange((v: number) => push({ damping: v }));
  skel.add(model, 'naturalPosing').name('natural posing').onChange((v: boolean) => push({ naturalPosing: v }));
  skel.add(model, 'plantFeet').name('feet stay planted').onChange((v: boolean) => push({ plantFeet: v }));
  skel.add(model, 'chainLength', 0, 12, 1).name('IK chain length (0 = default)').onChange((v: number) => push({ chainLength: v }));
  skel.close();
  const walk = gui.addFolder('Walk');
  walk.add(model, 'follow').name('camera follows').onChange((v: boolean) => push({ follow: v }));
  walk.add(model, 'step').name('one step (Space)');
  if (options.file) {
    const f = options.file;
    const file = gui.addFolder('File');
    file.add(f, 'record').name('record / stop video (V)');
    file.add(f, 'exportAnimation').name('export animated .glb (G)');
    if (f.exportAnimationCompact) file.add(f, 'exportAnimationCompact').name('export animated .glb (compact)');
    file.add(f, 'exportRecording').name('export the last 10 s as .glb');
    file.add(f, 'exportGlb').name('export body .glb');
    file.add(f, 'exportSkeleton').name('export skeleton + pose .json');
    file.add(f, 'exportCharacter').name('export posed character .json');
    file.add(f, 'importFile').name('import character, skeleton or rigged glTF…');
    if (f.share) file.add(f, 'share').name('share: a link with this character and pose');
    if (f.startOver) file.add(f, 'startOver').name('start over with a built-in character');
    file.close();
  }
  if (options.keyframes) {
    const k = options.keyframes;
    const frames = gui.addFolder('Keyframes');
    const shown = { get saved() { return `${k.count()} saved`; } };
    frames.add(shown, 'saved').name('keyframes').disable().listen();
    frames.add(k, 'save').name('save pose (J)');
    frames.add(k, 'play').name('play (P)');
    frames.add(k, 'clear').name('clear');
    frames.close();
  }
  // An imported glTF's own clips: play one, pause on a frame and pose from there.
  const clips = gui.addFolder('Clips');
  const clipModel = { clip: '(none)', paused: false };
  let clipList: ReturnType<GUI['add']> | null = null;
  const playClip = () => {
    try {
      viewer.playClip(clipModel.clip === '(none)' ? null : clipModel.clip, clipModel.paused);
    } catch (e) {
      viewer.callbacks.onError?.(e instanceof Error ? e.message : String(e));
    }
  };
  const setClips = (names: readonly string[]) => {
    mapping?.refresh();
    clipList?.destroy();
    clipModel.clip = '(none)';
    clipModel.paused = false;
    clipList = clips.add(clipModel, 'clip', ['(none)', ...names]).name('play clip').onChange(playClip);
    clips.show(names.length > 0);
  };
  clips.add(clipModel, 'paused').name('paused (pose from here)').onChange(playClip);
  clips.add(model, 'lockFeet').name('feet locked while playing').onChange((v: boolean) => push({ lockFeet: v }));
  // An imported humanoid's mapping (role → joint), editable; refreshed with the clips on each character.
  const mapping: { refresh(): void } | null = mappingFolder(gui, viewer, (m) => viewer.callbacks.onError?.(m));
  setClips([]);
  const undo = gui.add(model, 'undo').name('undo (Ctrl/⌘+Z)');
  const redo = gui.add(model, 'redo').name('redo (Shift+Ctrl/⌘+Z)');
  const historyButtons = () => {
    undo.enable(viewer.canUndo);
    redo.enable(viewer.canRedo);
  };
  historyButtons();
  gui.add(model, 'reset').name('reset pose (R)');
  gui.add(model, 'help').name('help (?)');
  // Small screens: the panel starts folded so the character stays visible.
  if (globalThis.innerWidth !== undefined && globalThis.innerWidth < 640) gui.close();
  return {
    gui,
    refresh() {
      Object.assign(model, viewer.settings, { cellMm: viewer.settings.cellSize * 1000 });
      gui.controllersRecursive().forEach((c) => c.updateDisplay());
      build.show(viewer.settings.mode === 'build');
      historyButtons();
    },
    setCharacter(name: string) {
      model.character = name;
      characterList.options(isBuiltIn(name) ? [...CHARACTER_NAMES] : [...CHARACTER_NAMES, name]);
      gui.controllersRecursive().forEach((c) => c.updateDisplay());
    },
    setClips,
  };
}
