// Shows the viewers' DOM events on the example page (a file, not an inline script: CSP-safe).
const log = document.getElementById('log');
for (const type of ['skeg-ready', 'skeg-step', 'skeg-error']) {
  document.addEventListener(type, (e) => {
    const line = document.createElement('div');
    line.textContent = `${e.target.id}: ${type} ${JSON.stringify(e.detail)}`;
    log.prepend(line);
  });
}
