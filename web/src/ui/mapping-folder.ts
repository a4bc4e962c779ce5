// The panel's "Mapping" folder: an imported character's humanoid mapping (role → joint name),
// one dropdown per role and one for where it faces (from its toes at import: the walk starts
// that way; −z flips a character modelled facing away); a change derives the walk again (Viewer.setMapping) and is saved with
// the character. Hidden for characters without one.

import type GUI from 'lil-gui';
import type { HumanoidRoles } from '../gltf/humanoid.js';
import type { Viewer } from '../viewer/viewer.js';

const ROLES: readonly [Exclude<keyof HumanoidRoles, 'facing'>, string][] = [
  ['leftFoot', 'left foot'],
  ['rightFoot', 'right foot'],
  ['head', 'head'],
  ['hips', 'hips'],
];
const NONE = '(none)';
/** The headings the panel offers for where the character faces (radians from +z towards +x). */
const FACINGS: Record<string, number> = { '+z (front of glTF)': 0, '−z': Math.PI, '+x': Math.PI / 2, '−x': -Math.PI / 2 };

/** Adds the folder to `gui`; `refresh()` rebuilds it for the current character. */
export function mappingFolder(gui: GUI, viewer: Viewer, onError: (message: string) => void): { refresh(): void } {
  const folder = gui.addFolder('Mapping');
  const model: Record<string, string> = {};
  const refresh = () => {
    for (const c of [...folder.controllers]) c.destroy();
    const mapping = viewer.mapping;
    const c = viewer.character;
    folder.show(mapping !== null && c !== null);
    if (!mapping || !c) return;
    const joints = [NONE, ...c.rig.jointNames];
    const facing = { heading: mapping.facing ?? 0 };
    const apply = () => {
      const roles = Object.fromEntries(ROLES.map(([r]) => [r, model[r] === NONE ? undefined : model[r]])) as HumanoidRoles;
      try {
        viewer.setMapping({ ...roles, ...(facing.heading ? { facing: facing.heading } : {}) });
      } catch (e) {
        onError(e instanceof Error ? e.message : String(e));
      }
    };
    for (const [role, label] of ROLES) {
      model[role] = mapping[role] as string | undefined ?? NONE;
      folder.add(model, role, joints).name(label).onChange(apply);
    }
    // Where it faces (from its toes at import): the walk starts that way; flip it here.
    const options = { ...FACINGS };
    if (!Object.values(options).some((h) => Math.abs(h - facing.heading) < 1e-9)) options[`${Math.round((facing.heading * 180) / Math.PI)}° (from its toes)`] = facing.heading;
    folder.add(facing, 'heading', options).name('faces').onChange(apply);
  };
  folder.close();
  refresh();
  return { refresh };
}
