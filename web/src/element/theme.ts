// Theming <skeg-viewer> from the page's CSS. The shadow styles read custom properties with
// defaults (the list below, also in README), and the status line and error box are exposed as
// `::part(status)` and `::part(error)`. The WebGL background is not CSS: it comes from the
// `background` attribute, else `--skeg-background` as computed when the viewer starts.

/** The custom properties the element reads, with their defaults. */
export const THEME_PROPERTIES = {
  '--skeg-background': '#1d2330',
  '--skeg-status-color': '#e8ecf3',
  '--skeg-status-background': '#1d2330cc',
  '--skeg-status-font': '12px/1.3 system-ui, sans-serif',
  '--skeg-error-background': '#5a1d24e6',
  '--skeg-error-color': '#ffe3e3',
  '--skeg-focus-ring': '#6cc4ff',
} as const;

/** `var(--name, default)` for one of THEME_PROPERTIES. */
export function themed(name: keyof typeof THEME_PROPERTIES): string {
  return `var(${name}, ${THEME_PROPERTIES[name]})`;
}

/** The scene's background for `el`: its `background` attribute, else `--skeg-background`, else the default. */
export function backgroundOf(el: Element): string {
  const attribute = el.getAttribute('background');
  if (attribute !== null) return attribute;
  const css = getComputedStyle(el).getPropertyValue('--skeg-background').trim();
  return css || THEME_PROPERTIES['--skeg-background'];
}
