// The on-screen help, generated from the key table: grouped by task (walk, pose, build, view,
// files), each group folded but the one of the current mode, so it opens at a few lines; a
// search box shows every row that matches across the groups; on a touch screen the gestures and
// the toolbar come first and open. Where it sits (clear of the toolbar) is the owner's CSS.

import { HELP_TASKS, KEY_BINDINGS, POINTER_HELP, type HelpTask } from '../controls/keys.js';

export interface HelpOptions {
  /** The viewer's mode when the help opens: its group starts open (walk → Walk, interactive → Pose, build → Build). */
  mode?: () => string | undefined;
  /** A touch screen: the gestures and toolbar first, open (default: `(pointer: coarse)`). */
  touch?: boolean;
}

export interface Help {
  readonly element: HTMLElement;
  /** Shows (true), hides (false) or flips the help; shown, the current mode's group is open. */
  toggle(show?: boolean): void;
  visible(): boolean;
  /** Shows only the rows whose text contains `query` (case-insensitive; '' shows the groups folded again). */
  search(query: string): void;
}

const MODE_TASK: Record<string, HelpTask> = { walk: 'walk', interactive: 'pose', build: 'build' };

function row(label: string, description: string, mode?: string): string {
  const tag = mode ? ` <span class="skeg-help-mode">${mode}</span>` : '';
  return `<tr><th><kbd>${label}</kbd></th><td>${description}${tag}</td></tr>`;
}

function group(key: string, title: string, rows: string[]): string {
  return `<details class="skeg-help-group" data-group="${key}"><summary>${title} <span class="skeg-help-count">${rows.length}</span></summary><table>${rows.join('')}</table></details>`;
}

/** Builds the help panel (hidden until `toggle()`); the caller places it. */
export function createHelp(options: HelpOptions = {}): Help {
  const touch = options.touch ?? (typeof matchMedia === 'function' && matchMedia('(pointer: coarse)').matches);
  const element = document.createElement('div'); // role="dialog" is not allowed on an <aside>
  element.className = 'skeg-help';
  element.setAttribute('role', 'dialog');
  element.setAttribute('aria-label', 'Help: keys and gestures');
  element.hidden = true;
  const gestures = group('touch', 'Touch and toolbar', POINTER_HELP.filter((p) => p.touch).map((p) => row(p.label, p.description, p.mode)));
  const tasks = HELP_TASKS.map(({ task, title }) => group(task, title, [
    ...POINTER_HELP.filter((p) => !p.touch && p.task === task).map((p) => row(p.label, p.description, p.mode)),
    ...KEY_BINDINGS.filter((b) => b.task === task).map((b) => row(b.label, b.description, b.mode)),
  ]));
  element.innerHTML =
    `<h2>Help</h2>` +
    `<input type="search" class="skeg-help-search" placeholder="Search: pin, walk, export…" aria-label="Search the help" autocomplete="off">` +
    (touch ? gestures + tasks.join('') : tasks.join('') + gestures) +
    `<p class="skeg-help-none" hidden>Nothing matches.</p>` +
    `<p class="skeg-help-foot">${touch ? 'Close with the button above, or' : 'Press'} <kbd>?</kbd> or <kbd>H</kbd> to close.</p>`;
  // A close button for fingers (and anyone without the keys).
  const close = document.createElement('button');
  close.type = 'button';
  close.className = 'skeg-help-close';
  close.textContent = 'Close';
  close.addEventListener('click', () => (element.hidden = true));
  element.prepend(close);

  const groups = [...element.querySelectorAll<HTMLDetailsElement>('.skeg-help-group')];
  const input = element.querySelector<HTMLInputElement>('.skeg-help-search')!;
  const none = element.querySelector<HTMLElement>('.skeg-help-none')!;
  /** Folded but the mode's group (and, on a touch screen, the gestures). */
  const fold = (ask = true) => {
    const task = (ask ? MODE_TASK[options.mode?.() ?? ''] : undefined) ?? 'walk';
    for (const g of groups) g.open = g.dataset.group === task || (touch && g.dataset.group === 'touch');
  };
  const search = (query: string) => {
    const q = query.trim().toLowerCase();
    let shown = 0;
    for (const g of groups) {
      let rows = 0;
      for (const tr of g.querySelectorAll('tr')) {
        const match = q === '' || (tr.textContent ?? '').toLowerCase().includes(q);
        tr.hidden = !match;
        if (match) rows++;
      }
      g.hidden = rows === 0;
      // The count says how many rows it shows: all of them, or those that match.
      const count = g.querySelector('.skeg-help-count');
      if (count) count.textContent = String(rows);
      shown += rows;
    }
    none.hidden = shown > 0;
    if (q === '') fold();
    else for (const g of groups) g.open = true;
  };
  input.addEventListener('input', () => search(input.value));
  fold(false); // the mode is asked when the help opens (the owner's viewer may not exist yet)
  return {
    element,
    toggle(show?: boolean) {
      const open = show ?? element.hidden;
      if (open && element.hidden && input.value === '') fold();
      element.hidden = !open;
    },
    visible: () => !element.hidden,
    search(query: string) {
      input.value = query;
      search(query);
    },
  };
}
