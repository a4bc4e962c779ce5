// The panel's Build folder (lil-gui): start from a template, X-mirror, capsules, and the
// selected ball's size, part, colour, walk mark and deletion. Every change is a build-mode edit
// (web/src/viewer/build-mode.ts); the folder shows the selection as it changes.

import type GUI from 'lil-gui';
import { TEMPLATE_NAMES, type TemplateName } from '../build/templates.js';
import type { PartBlend } from '../build/parts.js';
import type { Viewer } from '../viewer/viewer.js';

const BLENDS: Record<string, PartBlend> = {
  'one surface with its parent': 'joined',
  'own part, blends with parent': 'own',
  'own part, blends with nothing': 'apart',
};

/** Adds the Build folder to `gui`; `show(on)` shows it (build mode) or hides it. */
export function addBuildFolder(gui: GUI, viewer: Viewer): { show(on: boolean): void } {
  const b = viewer.build;
  const folder = gui.addFolder('Build');
  const model = {
    template: 'one bone' as TemplateName,
    start: () => b.useTemplate(model.template),
    get mirror() {
      return b.mirror;
    },
    set mirror(on: boolean) {
      b.setMirror(on);
    },
    get capsules() {
      return b.capsules;
    },
    set capsules(on: boolean) {
      b.setCapsules(on);
    },
    get selected() {
      return b.selected ?? '(click a ball)';
    },
    radius: 0.2,
    blend: 'joined' as PartBlend,
    color: '#b0b4bc',
    feet: () => b.mark('feet'),
    head: () => b.mark('head'),
    front: () => b.mark('front'),
    remove: () => b.deleteSelected(),
  };
  folder.add(model, 'template', [...TEMPLATE_NAMES]).name('template');
  folder.add(model, 'start').name('start from the template');
  folder.add(model, 'mirror').name('X-mirror (L)').listen();
  folder.add(model, 'capsules').name('capsules along bones (C)').listen();
  folder.add(model, 'selected').name('selected').disable().listen();
  const radius = folder.add(model, 'radius', 0.03, 0.8, 0.005).name('ball radius (wheel, [ ])');
  radius.onChange((v: number) => b.setRadius(v, false)).onFinishChange((v: number) => b.setRadius(v, true));
  const blend = folder.add(model, 'blend', BLENDS).name('part').onChange((v: PartBlend) => b.setBlend(v));
  const color = folder.addColor(model, 'color').name('colour').onFinishChange((v: string) => b.setColor(v));
  folder.add(model, 'feet').name('mark as the feet (T)');
  folder.add(model, 'head').name('mark as the head (Y)');
  folder.add(model, 'front').name('mark as the front (U)');
  folder.add(model, 'remove').name('delete with its subtree (Del)');
  // The selection's values follow the viewer: read again when the character (every edit
  // rebuilds it) or the selection changed, so an idle panel reads nothing.
  let seen: unknown = null;
  let seenSelection: string | null | undefined;
  const sync = () => {
    if (viewer.character !== seen || b.selected !== seenSelection) {
      seen = viewer.character;
      seenSelection = b.selected;
      model.radius = b.radius || model.radius;
      model.blend = b.blend;
      model.color = b.color;
      for (const c of [radius, blend, color]) c.updateDisplay();
    }
    requestAnimationFrame(sync);
  };
  requestAnimationFrame(sync);
  folder.show(viewer.settings.mode === 'build');
  return {
    show(on: boolean) {
      folder.show(on);
      if (on) folder.open();
    },
  };
}
