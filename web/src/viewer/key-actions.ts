// Key actions: what each action of the key table (controls/keys.ts, which also makes the help)
// does to a viewer, as a table rather than a switch, and the keyboard routing into it: the
// mode filter, held keys (walking while W is down) and auto-repeat.

import type { Character } from '../character.js';
import { bindingFor, type KeyAction } from '../controls/keys.js';
import { report, type ViewerCallbacks } from './callbacks.js';
import type { BuildMode } from './build-mode.js';
import type { CameraRig } from './camera-rig.js';
import type { ViewerSettings } from './settings.js';

const TURN_STEP = (15 * Math.PI) / 180;
/** Distance factor of one zoom-in press. */
const ZOOM = 0.9;

/** What key actions change on their viewer. */
export interface ActionHost {
  readonly settings: ViewerSettings;
  readonly character: Character | null;
  readonly callbacks: ViewerCallbacks;
  readonly build: BuildMode;
  step(): void;
  reset(): void;
  undo(): boolean;
  redo(): boolean;
  applySettings(patch: Partial<ViewerSettings>): void;
}

type Action = (host: ActionHost, camera: CameraRig) => void;
type Toggle = 'follow' | 'showBody' | 'showSkeleton' | 'wireframe';

const toggle = (key: Toggle): Action => (host) => host.applySettings({ [key]: !host.settings[key] });
const NEXT_MODE = { walk: 'interactive', interactive: 'build', build: 'walk' } as const;
/** The ball factor of one [ or ] press. */
const BALL_STEP = 1.12;

/** Every action; null for those the owner handles (it has the character list, help, recorder, timeline). */
const ACTIONS: Readonly<Record<KeyAction, Action | null>> = {
  step: (host) => host.step(),
  walk: null, // a held key: see `KeyActions.syncWalking`
  turnLeft: (host) => host.character?.gait?.turn(TURN_STEP),
  turnRight: (host) => host.character?.gait?.turn(-TURN_STEP),
  follow: toggle('follow'),
  cameraFront: (_, camera) => camera.view(0, 0.5, 2.6),
  cameraSide: (_, camera) => camera.view(2.6, 0.5, 0),
  cameraTop: (_, camera) => camera.view(0.01, 3, 0.01),
  zoomIn: (_, camera) => camera.zoom(ZOOM),
  zoomOut: (_, camera) => camera.zoom(1 / ZOOM),
  mode: (host) => host.applySettings({ mode: NEXT_MODE[host.settings.mode] }),
  body: toggle('showBody'),
  skeleton: toggle('showSkeleton'),
  wireframe: toggle('wireframe'),
  reset: (host) => host.reset(),
  nextCharacter: null,
  help: null,
  record: null,
  saveKeyframe: null,
  playKeyframes: null,
  exportAnimation: null,
  deleteJoint: (host) => host.build.deleteSelected(),
  mirror: (host) => host.build.setMirror(!host.build.mirror),
  capsules: (host) => host.build.setCapsules(!host.build.capsules),
  ballSmaller: (host) => host.build.scaleSelected(1 / BALL_STEP),
  ballBigger: (host) => host.build.scaleSelected(BALL_STEP),
  markFeet: (host) => host.build.mark('feet'),
  markHead: (host) => host.build.mark('head'),
  markFront: (host) => host.build.mark('front'),
  undo: (host) => host.undo(),
  redo: (host) => host.redo(),
};

export class KeyActions {
  /** Codes of the hold keys down now. */
  private readonly held = new Set<string>();

  constructor(private readonly host: ActionHost, private readonly camera: CameraRig) {}

  /** Keyboard input: call from keydown and keyup; returns true when the key was used. */
  handleKey(e: KeyboardEvent, down: boolean): boolean {
    const binding = bindingFor(e);
    if (!binding) return false;
    if (binding.mode && binding.mode !== this.host.settings.mode) return false;
    e.preventDefault();
    if (binding.hold) {
      if (down) this.held.add(e.code);
      else this.held.delete(e.code);
      this.syncWalking();
      return true;
    }
    if (!down || (e.repeat && !binding.repeat)) return true;
    try {
      this.act(binding.action);
    } catch (err) {
      report(this.host.callbacks, err);
    }
    return true;
  }

  /** Performs an action (also the panel's buttons). @throws Error from the action */
  act(action: KeyAction): void {
    ACTIONS[action]?.(this.host, this.camera);
  }

  /** Forgets held keys without touching the walk (the character is about to change). */
  forgetHeld(): void {
    this.held.clear();
  }

  /** Forgets held keys (focus lost): continuous walking stops unless auto-walk is on. */
  release(): void {
    this.held.clear();
    this.syncWalking();
  }

  /** Walks continuously while a hold key is down or auto-walk is on (walk mode only). */
  syncWalking(): void {
    const c = this.host.character;
    if (!c?.gait || this.host.settings.mode !== 'walk') return;
    c.gait.setWalking(this.host.settings.autoWalk || this.held.size > 0);
  }
}
