// The panel's "Mapping" folder: an imported character's humanoid mapping (role → joint name),
// one dropdown per role; a change derives the walk again (Viewer.setMapping) and is saved with
// the character. Hidden for characters without one.

import type GUI from 'lil-gui';
import type { HumanoidRoles } from '../gltf/humanoid.js';
import type { Viewer } from '../viewer/viewer.js';

const ROLES: readonly [keyof HumanoidRoles, string][] = [
  ['leftFoot', 'left foot'],
  ['rightFoot', 'right foot'],
  ['head', 'head'],
  ['hips', 'hips'],
];
const NONE = '(none)';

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
    for (const [role, label] of ROLES) {
      model[role] = mapping[role] ?? NONE;
      folder.add(model, role, joints).name(label).onChange(() => {
        const roles = Object.fromEntries(ROLES.map(([r]) => [r, model[r] === NONE ? undefined : model[r]])) as HumanoidRoles;
        try {
          viewer.setMapping(roles);
        } catch (e) {
          onError(e instanceof Error ? e.message : String(e));
        }
      });
    }
  };
  folder.close();
  refresh();
  return { refresh };
}
