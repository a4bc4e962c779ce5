// The on-screen help: every key and mouse action, generated from the key table.

import { KEY_BINDINGS, POINTER_HELP } from '../controls/keys.js';

function row(label: string, description: string, mode?: string): string {
  const tag = mode ? ` <span class="skeg-help-mode">${mode}</span>` : '';
  return `<tr><th><kbd>${label}</kbd></th><td>${description}${tag}</td></tr>`;
}

/** Builds the help panel (hidden until `toggle()`); the caller places it. */
export function createHelp(): { element: HTMLElement; toggle(show?: boolean): void; visible(): boolean } {
  const element = document.createElement('div'); // role="dialog" is not allowed on an <aside>
  element.className = 'skeg-help';
  element.setAttribute('role', 'dialog');
  element.setAttribute('aria-label', 'Keys and mouse');
  element.hidden = true;
  element.innerHTML =
    `<h2>Keys and mouse</h2><table>` +
    KEY_BINDINGS.map((b) => row(b.label, b.description, b.mode)).join('') +
    POINTER_HELP.map((p) => row(p.label, p.description, p.mode)).join('') +
    `</table><p class="skeg-help-foot">Press <kbd>?</kbd> or <kbd>H</kbd> to close.</p>`;
  // A close button for fingers (and anyone without the keys).
  const close = document.createElement('button');
  close.type = 'button';
  close.className = 'skeg-help-close';
  close.textContent = 'Close';
  close.addEventListener('click', () => (element.hidden = true));
  element.prepend(close);
  return {
    element,
    toggle(show?: boolean) {
      element.hidden = !(show ?? element.hidden);
    },
    visible: () => !element.hidden,
  };
}
