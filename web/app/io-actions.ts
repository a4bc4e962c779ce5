// The app's File and Keyframes actions: record the canvas (V), export the body (.glb), the
// skeleton + pose or the posed character (.json), import a file by picker or by dropping it on
// the canvas, save / play / clear keyframes (J / P). Wired to the panel, the keys and the HUD's
// recording indicator; exposed to the browser tests as `window.skeg.io`.

import {
  CanvasRecorder, ImportError, KEY_BINDINGS, PoseTimeline, applyImport, download, exportBodyGlb, exportFileName, formatElapsed,
  planImport, posedCharacter, readImportFile, posedSkeleton, toJsonText, type ImportPlan, type KeyAction, type Viewer,
} from '../src/index.js';

export interface IoActionsOptions {
  /** Shows an error in the page. */
  showError(message: string): void;
  /** Shows a one-line note (status line). */
  showNote(text: string): void;
  /** The recording indicator (shown while recording) and its time element. */
  indicator: HTMLElement;
  indicatorTime: HTMLElement;
  /** The hidden file input of the import picker. */
  picker: HTMLInputElement;
}

export type IoActions = ReturnType<typeof createIoActions>;

const OWN_ACTIONS: ReadonlySet<KeyAction> = new Set(['record', 'saveKeyframe', 'playKeyframes', 'exportAnimation']);

export function createIoActions(viewer: Viewer, options: IoActionsOptions) {
  const recorder = new CanvasRecorder(viewer.canvas);
  const timeline = new PoseTimeline();
  // Undo and the autosave keep the keyframes with each state.
  viewer.history.keyframes = timeline;
  const errors: string[] = [];
  let lastRecording: Blob | null = null;
  let lastImport: ImportPlan | null = null;
  let playingRig: unknown = null;

  const fail = (e: unknown) => {
    const message = e instanceof Error ? e.message : String(e);
    errors.push(message);
    options.showError(message);
  };
  const character = () => {
    const c = viewer.character;
    if (!c) throw new Error('no character is loaded');
    return c;
  };
  const guard = <A extends unknown[]>(f: (...a: A) => unknown) => (...a: A) => {
    try {
      const r = f(...a);
      if (r instanceof Promise) r.catch(fail);
    } catch (e) {
      fail(e);
    }
  };

  const updateIndicator = () => {
    options.indicator.hidden = !recorder.recording;
    if (recorder.recording) options.indicatorTime.textContent = formatElapsed(recorder.elapsed);
  };

  /** Starts recording, or stops and downloads the video; resolves with the video when stopping. */
  async function record(): Promise<Blob | null> {
    if (!recorder.recording) {
      recorder.start();
      updateIndicator();
      options.showNote('recording… press V (or the button) again to stop');
      return null;
    }
    const blob = await recorder.stop();
    updateIndicator();
    lastRecording = blob;
    const name = exportFileName(viewer.character?.name ?? 'skeg', 'webm');
    download(blob, name);
    options.showNote(`saved ${name} (${formatElapsed(recorder.elapsed)}, ${(blob.size / 1024).toFixed(0)} kB)`);
    return blob;
  }

  /** The body as it is drawn now (re-meshed if hidden) as .glb; resolves with the bytes. */
  async function exportGlb(): Promise<ArrayBuffer> {
    const c = character();
    if (!viewer.settings.showBody) {
      // The viewer meshes only a shown body: mesh it as the viewer would.
      const { cellSize, resolution, iso } = viewer.settings;
      c.polygonize({ iso, cellSize: cellSize > 0 ? cellSize : undefined, resolution: cellSize <= 0 && resolution > 0 ? resolution : undefined });
    }
    const bytes = await exportBodyGlb(c.body, c.name);
    const name = exportFileName(c.name, 'glb');
    download(new Blob([bytes], { type: 'model/gltf-binary' }), name);
    options.showNote(`saved ${name} (${c.body.triangleCount.toLocaleString('en')} triangles)`);
    return bytes;
  }

  /** An animated, skinned .glb of the character (keyframes, else the walk, else the pose), compact (quantised) or not; downloaded. */
  async function exportAnimation(compact = false): Promise<Uint8Array> {
    const c = character();
    options.showNote('exporting…');
    const { bytes, note } = await viewer.exportAnimation({ keyframes: Array.from({ length: timeline.count }, (_, i) => timeline.keyframe(i)), compact });
    const name = exportFileName(c.name, 'glb', compact ? 'animated-compact' : 'animated');
    download(new Blob([bytes as Uint8Array<ArrayBuffer>], { type: 'model/gltf-binary' }), name);
    options.showNote(`saved ${name}: ${note}`);
    return bytes;
  }

  /** The last 10 s of what the character did (dragged, walked, played) as an animated .glb (an imported file: its own, with the clip added); downloaded. */
  async function exportRecording(): Promise<Uint8Array> {
    const c = character();
    const { bytes, note } = await viewer.exportAnimation({ recording: viewer.recording.clip() });
    const name = exportFileName(c.name, 'glb', 'recording');
    download(new Blob([bytes as Uint8Array<ArrayBuffer>], { type: 'model/gltf-binary' }), name);
    options.showNote(`saved ${name}: ${note}`);
    return bytes;
  }

  function exportSkeleton(): string {
    const c = character();
    const text = toJsonText(posedSkeleton(c.rig, c.document.skeleton));
    const name = exportFileName(c.name, 'json', 'skeleton');
    download(new Blob([text], { type: 'application/json' }), name);
    options.showNote(`saved ${name}`);
    return text;
  }

  function exportCharacter(): string {
    const c = character();
    const text = toJsonText(posedCharacter(c.rig, c.document));
    const name = exportFileName(c.name, 'json', 'character');
    download(new Blob([text], { type: 'application/json' }), name);
    options.showNote(`saved ${name}`);
    return text;
  }

  /** Imports one file; on error shows the message and resolves with null (the scene is unchanged). */
  async function importOne(file: File): Promise<ImportPlan | null> {
    if (/\.(glb|gltf)$/i.test(file.name)) {
      try {
        timeline.stop();
        await viewer.loadGltf(await file.arrayBuffer(), file.name);
        options.showNote(viewer.status);
      } catch (e) {
        fail(e);
      }
      return null;
    }
    try {
      const plan = planImport(file.name, await readImportFile(file), viewer.character?.document ?? null);
      // Only a good file stops a playback: a bad one changes nothing.
      timeline.stop();
      applyImport(viewer, plan);
      viewer.commitEdit(`import ${file.name}`);
      lastImport = plan;
      options.showNote(`imported ${plan.note}`);
      return plan;
    } catch (e) {
      fail(e instanceof ImportError ? e : new ImportError(file.name, e instanceof Error ? e.message : String(e)));
      return null;
    }
  }

  options.picker.addEventListener('change', () => {
    const file = options.picker.files?.[0];
    options.picker.value = '';
    if (file) void importOne(file);
  });

  // Drag and drop onto the canvas.
  const canvas = viewer.canvas;
  const stageEl = canvas.parentElement ?? canvas;
  canvas.addEventListener('dragover', (e) => {
    if (!e.dataTransfer?.types.includes('Files')) return;
    e.preventDefault();
    e.dataTransfer.dropEffect = 'copy';
    stageEl.classList.add('dropping');
  });
  canvas.addEventListener('dragleave', () => stageEl.classList.remove('dropping'));
  canvas.addEventListener('drop', (e) => {
    e.preventDefault();
    stageEl.classList.remove('dropping');
    const files = e.dataTransfer?.files;
    if (!files || files.length === 0) {
      fail('nothing to import: drop a .json character or skeleton file, or a rigged .glb / .gltf');
      return;
    }
    if (files.length > 1) options.showNote(`importing ${files[0]!.name} (one file at a time)`);
    void importOne(files[0]!);
  });

  function saveKeyframe(): number {
    const n = timeline.save(character().rig);
    viewer.commitEdit(`keyframe ${n}`);
    options.showNote(`keyframe ${n} saved`);
    return n;
  }

  function playKeyframes(secondsPerKeyframe = 1): void {
    const c = character();
    if (timeline.count === 0) throw new Error('no keyframes: save a pose first (J)');
    if (viewer.settings.mode !== 'interactive') viewer.applySettings({ mode: 'interactive' });
    // Pins are goals too: the timeline's goals would take them over.
    for (const j of [...viewer.pins.keys()]) viewer.pinJoint(c.rig.jointNames[j]!, false);
    timeline.play(c.rig, { secondsPerKeyframe });
    playingRig = c.rig;
    options.showNote(`playing ${timeline.count} keyframe${timeline.count === 1 ? '' : 's'}`);
  }

  function clearKeyframes(): void {
    timeline.clear();
    viewer.commitEdit('clear keyframes');
    options.showNote('keyframes cleared');
  }

  timeline.onKeyframe = (i, d) => options.showNote(`keyframe ${i + 1} of ${timeline.count} reached (${(d * 1000).toFixed(3)} mm)`);

  // Per frame: the indicator's clock and the timeline's playback.
  let last = -1;
  const tick = (now: number) => {
    const dt = last < 0 ? 0 : Math.min(0.1, (now - last) / 1000);
    last = now;
    if (recorder.recording) updateIndicator();
    if (timeline.playing) {
      if (viewer.character?.rig !== playingRig || viewer.settings.mode !== 'interactive') timeline.stop();
      else {
        try {
          timeline.update(dt);
        } catch (e) {
          timeline.stop();
          fail(e);
        }
      }
    }
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);

  /** Keys of this module (V, J, P, G); returns true when the key was used. */
  function handleKey(e: KeyboardEvent, down: boolean): boolean {
    if (e.ctrlKey || e.metaKey || e.altKey) return false;
    const binding = KEY_BINDINGS.find((b) => OWN_ACTIONS.has(b.action) && b.codes.includes(e.code));
    if (!binding) return false;
    e.preventDefault();
    if (!down || e.repeat) return true;
    if (binding.action === 'record') guard(record)();
    else if (binding.action === 'saveKeyframe') guard(saveKeyframe)();
    else if (binding.action === 'exportAnimation') guard(exportAnimation)();
    else guard(playKeyframes)();
    return true;
  }

  return {
    recorder,
    timeline,
    errors,
    get lastRecording() {
      return lastRecording;
    },
    get lastImport() {
      return lastImport;
    },
    record,
    exportGlb,
    exportAnimation,
    exportRecording,
    exportSkeleton,
    exportCharacter,
    importFile: importOne,
    openPicker: () => options.picker.click(),
    saveKeyframe,
    playKeyframes,
    clearKeyframes,
    handleKey,
    /** The panel's File and Keyframes folders. */
    panel: {
      file: { record: guard(record), exportAnimation: guard(() => exportAnimation()), exportAnimationCompact: guard(() => exportAnimation(true)), exportRecording: guard(exportRecording), exportGlb: guard(exportGlb), exportSkeleton: guard(exportSkeleton), exportCharacter: guard(exportCharacter), importFile: () => options.picker.click() },
      keyframes: { save: guard(saveKeyframe), play: guard(() => playKeyframes()), clear: guard(clearKeyframes), count: () => timeline.count },
    },
  };
}
