// Fills the grid with 24 lazy viewers: the three built-in characters in turn, each with its
// own background; the last one has a poster image instead of the name placeholder.
const CHARACTERS = ['penguin', 'barbapapa', 'noseguy'];
const BACKGROUNDS = ['#dfe7f1', '#efe4d8', '#e3efe0', '#ece3f0'];
const grid = document.getElementById('grid');
for (let i = 0; i < 24; i++) {
  const figure = document.createElement('figure');
  const viewer = document.createElement('skeg-viewer');
  viewer.id = `v${i}`;
  viewer.setAttribute('character', CHARACTERS[i % 3]);
  viewer.setAttribute('resolution', '32');
  viewer.setAttribute('background', BACKGROUNDS[i % 4]);
  if (i === 23) viewer.setAttribute('poster', '../public/favicon.svg');
  const caption = document.createElement('figcaption');
  caption.textContent = `${i + 1}. ${CHARACTERS[i % 3]}`;
  figure.append(viewer, caption);
  grid.append(figure);
}
