// File names and downloads for what the app saves (videos, glTF, skeleton and character files).

/** `2026-12-12-082419`: local date and time, sortable, safe in file names. */
export function fileStamp(date: Date = new Date()): string {
  const p = (n: number) => String(n).padStart(2, '0');
  return `${date.getFullYear()}-${p(date.getMonth() + 1)}-${p(date.getDate())}-${p(date.getHours())}${p(date.getMinutes())}${p(date.getSeconds())}`;
}

/** A name safe in file names: lower case, runs of other characters become '-'. */
export function slug(name: string): string {
  return name.toLowerCase().replace(/[^a-z0-9]+/g, '-').replace(/^-+|-+$/g, '') || 'character';
}

/**
 * `skeg-<character>[-<kind>]-<date-time>.<ext>`, e.g. `skeg-nose-guy-2026-12-12-082419.webm`,
 * `skeg-penguin-skeleton-2026-12-12-082419.json`.
 */
export function exportFileName(character: string, ext: string, kind = '', date: Date = new Date()): string {
  return `skeg-${slug(character)}${kind ? `-${kind}` : ''}-${fileStamp(date)}.${ext}`;
}

/** Saves `data` as a download named `name` (an object URL on a temporary link). */
export function download(data: Blob, name: string): void {
  const url = URL.createObjectURL(data);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.style.display = 'none';
  document.body.appendChild(a);
  a.click();
  a.remove();
  // Revoking at once can cancel the download in some browsers: give it a moment.
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}
