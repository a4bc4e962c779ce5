// The app's session: autosave (the last state survives a reload), "Share" (a link with the
// character and pose, or a downloaded file when too big) and "start over with a built-in
// character". At start: a share link in the hash first, else the autosave (unless the URL
// names a file to load). Exposed to the browser tests as `window.skeg.session`.

import {
  Autosave, readShared, shareLink, sharedPayload, type PoseTimeline, type SessionState, type Viewer,
} from '../src/index.js';

export interface SessionActionsOptions {
  showError(message: string): void;
  showNote(text: string): void;
  /** Downloads the posed character file (the fallback of a link too long). */
  exportCharacter(): string;
}

export type SessionActions = ReturnType<typeof createSessionActions>;

export function createSessionActions(viewer: Viewer, timeline: PoseTimeline, options: SessionActionsOptions) {
  const autosave = new Autosave({ onError: options.showError });
  let quiet = false;

  /** The history's current state, unless an imported glTF is shown (its file is not kept). */
  const saved = (): SessionState | null => (viewer.importedGltf ? null : viewer.history.history.current);

  /** The viewer's history changed: save a moment later. */
  function changed(): void {
    if (quiet) return;
    // A link put in the address bar by `share` is stale once the state changes.
    if (sharedPayload(location.hash) !== null) history.replaceState(null, '', location.pathname + location.search);
    if (!viewer.importedGltf) autosave.schedule(saved);
  }
  addEventListener('pagehide', () => autosave.flush());
  addEventListener('visibilitychange', () => document.visibilityState === 'hidden' && autosave.flush());

  /**
   * Shows `state`: its character and keyframes, and its pose in interactive mode (`pose:
   * 'always'` switches to it; a walk starts from the rest pose, as always). The history
   * starts from what is shown.
   */
  function apply(state: SessionState, label: string, pose: 'always' | 'interactive'): void {
    quiet = true;
    try {
      if (pose === 'always' && viewer.settings.mode !== 'interactive') viewer.applySettings({ mode: 'interactive' });
      viewer.setCharacter(state.document);
      const c = viewer.character!;
      if (viewer.settings.mode === 'interactive') {
        viewer.setRoot(state.pose.root);
        viewer.setPose(state.pose.rotations, state.pose.rootPosition);
      }
      timeline.clear();
      for (const k of state.keyframes) timeline.add(k, c.rig.jointNames);
      viewer.history.restart(label);
    } finally {
      quiet = false;
    }
  }

  /**
   * At start: opens the share link in the hash, else the autosave; true when one was shown.
   * A broken link or entry gives a message and false (the caller loads the default).
   */
  async function restore(options2: { src?: string }): Promise<boolean> {
    const payload = sharedPayload(location.hash);
    if (payload !== null) {
      // The link's state is shown once; a reload then finds it in the autosave.
      history.replaceState(null, '', location.pathname + location.search);
      try {
        apply(await readShared(payload), 'shared link', 'always');
        options.showNote(`opened a shared link: ${viewer.character!.name} · drag to pose it, File → share to pass it on`);
        autosave.schedule(saved);
        return true;
      } catch (e) {
        options.showError(`This share link is broken (${e instanceof Error ? e.message : String(e)}): showing a built-in character instead.`);
        return false;
      }
    }
    if (options2.src) return false;
    const read = autosave.load();
    if (read === null) return false;
    if ('error' in read) {
      options.showError(`${read.error}; starting with a built-in character`);
      return false;
    }
    try {
      apply(read.state, 'restored', 'interactive');
      options.showNote(`restored your last session (${viewer.character!.name}) · File → start over for a built-in character`);
      return true;
    } catch (e) {
      options.showError(`the saved session was ignored: ${e instanceof Error ? e.message : String(e)}`);
      return false;
    }
  }

  /** A link with the character and pose shown now (copied to the clipboard), or the file downloaded when too long. */
  async function share(): Promise<{ url: string } | { file: string }> {
    const state = viewer.history.capture();
    if (!state) throw new Error('no character is loaded');
    if (viewer.importedGltf) throw new Error('an imported glTF cannot be shared by link (the file is not in it): export it instead');
    const link = await shareLink(state, location.href);
    if ('tooLong' in link) {
      const text = options.exportCharacter();
      options.showNote(`too big for a link (${link.tooLong.toLocaleString('en')} characters): the posed character was downloaded as a file instead`);
      return { file: text };
    }
    const size = `${link.url.length.toLocaleString('en')} characters`;
    try {
      await navigator.clipboard.writeText(link.url);
      options.showNote(`share link copied to the clipboard (${size})`);
    } catch {
      // No clipboard (permission, an insecure page): the address bar holds the link until the next edit.
      history.replaceState(null, '', link.url);
      options.showNote(`share link in the address bar (${size}): copy it from there`);
    }
    return link;
  }

  /** Forgets the autosave and the keyframes and loads the built-in `name` at rest, with a new history. */
  async function startOver(name: string): Promise<void> {
    autosave.clear();
    timeline.clear();
    quiet = true;
    try {
      await viewer.load(name);
      viewer.history.restart(`start ${name}`);
    } finally {
      quiet = false;
    }
    autosave.clear();
    options.showNote(`started over with the built-in ${name}; the saved session is cleared`);
  }

  return { autosave, changed, restore, share, startOver };
}
