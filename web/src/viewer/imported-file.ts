// An imported glTF's own features in the viewer: loading the file as the character (its skins
// the rig, its meshes the look), its clips (play, pause, stop) and its humanoid mapping (read,
// edit: the walk derived again). The Viewer delegates to it; it reaches the viewer only
// through the host below.

import type { Character, CharacterDocument } from '../character.js';
import { loadRiggedGltf, type RiggedGltf } from '../gltf/load.js';
import { importedCharacter, remapCharacter, type ImportedDocument } from '../gltf/imported-character.js';
import type { HumanoidRoles } from '../gltf/humanoid.js';
import type { ViewerHistory } from '../session/viewer-history.js';
import { report, type ViewerCallbacks } from './callbacks.js';
import type { CharacterLook } from './character-look.js';
import type { PointerPosing } from './pointer-posing.js';
import type { ViewerSettings } from './settings.js';
import { SkinnedLook } from './skinned-look.js';
import type { StatusLine } from './status-line.js';

/** Imported characters far from a person's size are shown at this height (metres). */
const FIT_HEIGHT = 1.2;

export interface ImportedFileHost {
  readonly character: Character | null;
  readonly settings: ViewerSettings;
  readonly callbacks: ViewerCallbacks;
  setCharacter(doc: CharacterDocument | string, look?: CharacterLook): Character;
  applySettings(patch: Partial<ViewerSettings>): void;
}

export interface ImportedFileParts {
  readonly status: StatusLine;
  readonly posing: PointerPosing;
  readonly history: ViewerHistory;
  /** The viewer's current look. */
  look(): CharacterLook;
}

export class ImportedFile {
  constructor(private readonly host: ImportedFileHost, private readonly parts: ImportedFileParts) {}

  /** The current look when it is an imported file's, else null. */
  private get skinned(): SkinnedLook | null {
    const look = this.parts.look();
    return look instanceof SkinnedLook ? look : null;
  }

  private requireCharacter(): Character {
    const c = this.host.character;
    if (!c) throw new Error('no character is loaded');
    return c;
  }

  /** The rigged glTF the current character was imported from, or null. */
  get file(): RiggedGltf | null {
    return this.skinned?.imported ?? null;
  }

  /**
   * Shows a rigged glTF (the bytes of `fileName`) as the character. On error (no skin, a broken
   * file) the current character stays and the message names the file.
   */
  async load(bytes: ArrayBuffer, fileName: string): Promise<Character> {
    let imported: RiggedGltf;
    try {
      imported = await loadRiggedGltf(bytes, fileName, { fitHeight: FIT_HEIGHT });
    } catch (e) {
      report(this.host.callbacks, e);
      throw e;
    }
    const { document, summary } = importedCharacter(imported);
    const character = this.host.setCharacter(document, new SkinnedLook(imported, this.host.callbacks));
    this.parts.status.set(summary);
    this.parts.history.restart(`import ${fileName}`);
    return character;
  }

  get clips(): readonly string[] {
    return this.skinned?.clipNames ?? [];
  }

  get clip(): { name: string; paused: boolean; time: number } | null {
    return this.skinned?.playing ?? null;
  }

  /** Plays a clip (null stops it); `pause` holds its frame, to pose from. @throws Error for no such clip */
  playClip(name: string | null, pause: boolean): void {
    const look = this.skinned;
    if (!look) throw new Error(`${this.requireCharacter().name} has no clips: only an imported glTF brings its own`);
    if (name === null) {
      look.stop();
      return;
    }
    if (this.host.settings.mode !== 'interactive') this.host.applySettings({ mode: 'interactive' });
    const { posing, status } = this.parts;
    if (look.playing?.name !== name) {
      posing.end();
      posing.pins.clear();
      look.play(name, this.requireCharacter());
      posing.applyMobility();
    }
    look.pause(pause);
    status.set(`clip ${name}${pause ? ' (paused: drag a joint to pose from here)' : ''}`);
  }

  get mapping(): HumanoidRoles | null {
    return (this.host.character?.document as Partial<ImportedDocument> | undefined)?.gltf?.mapping ?? null;
  }

  /** Derives the walk again from an edited mapping. @throws Error for a joint the rig does not have */
  setMapping(roles: HumanoidRoles): void {
    const { document, summary } = remapCharacter(this.requireCharacter().document as ImportedDocument, roles);
    this.host.setCharacter(document, this.parts.look());
    this.parts.status.set(summary);
  }
}
