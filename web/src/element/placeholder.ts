// What a <skeg-viewer> shows before its viewer draws: the `poster` image if given, else a
// light placeholder naming the character. Shown while a lazy viewer waits for the viewport
// and while WASM and the character load; hidden once the character is ready.

/** The character's display name from the `character` or `src` attribute ("penguin", "fox"). */
export function characterLabel(character: string | null, src: string | null): string {
  const source = (src || character || 'penguin').trim();
  const file = source.split(/[?#]/)[0]!.split('/').pop() || source;
  return file.replace(/\.(json|glb|gltf)$/i, '') || 'penguin';
}

/** The placeholder layer inside the shadow root. */
export class Placeholder {
  readonly element = document.createElement('div');
  private readonly image = document.createElement('img');
  private readonly label = document.createElement('span');

  constructor() {
    this.element.className = 'placeholder';
    this.element.setAttribute('part', 'placeholder');
    this.image.alt = '';
    this.image.decoding = 'async';
    this.label.className = 'label';
    this.element.append(this.image, this.label);
  }

  /** Shows the poster (when `poster` is a URL) or the character's name. */
  show(poster: string | null, character: string | null, src: string | null): void {
    const name = characterLabel(character, src);
    if (poster) {
      this.image.src = poster;
      this.image.alt = name;
      this.image.hidden = false;
      this.label.textContent = '';
    } else {
      this.image.removeAttribute('src');
      this.image.hidden = true;
      this.label.textContent = name;
    }
    this.element.hidden = false;
  }

  hide(): void {
    this.element.hidden = true;
  }

  /**
   * Hides the placeholder on the first animation frame where `drawn()` holds (the viewer has
   * drawn its character: a viewer loaded off-screen is paused and its canvas still empty), or
   * stops checking once `alive()` fails.
   */
  hideWhen(drawn: () => boolean, alive: () => boolean): void {
    const check = () => {
      if (!alive()) return;
      if (drawn()) this.hide();
      else requestAnimationFrame(check);
    };
    check();
  }

  get shown(): boolean {
    return !this.element.hidden;
  }
}

/** The placeholder's styles (part of the element's constructed stylesheet). */
export const PLACEHOLDER_STYLE = `
.placeholder { position: absolute; inset: 0; display: flex; align-items: center; justify-content: center; background: linear-gradient(160deg, #2a3142, #1d2330); color: #c9d2e3; font: 500 14px/1.3 system-ui, sans-serif; letter-spacing: 0.02em; text-transform: capitalize; }
.placeholder[hidden] { display: none; }
.placeholder img { position: absolute; inset: 0; width: 100%; height: 100%; object-fit: contain; }
.placeholder img[hidden] { display: none; }
`;
