// Draws every chart of the page (the specs above) and records, for the tests and the reader,
// how many drew and what went wrong.
const errors = [];
function report(e) {
  errors.push(String(e));
  document.body.dataset.errors = errors.length;
  document.getElementById('errors').textContent = errors.join('\n');
}
window.addEventListener('error', (e) => report(e.message));
Promise.all(Object.entries(specs).map(([id, spec]) =>
  vegaEmbed('#' + id, spec, {actions: false, renderer: 'svg'})))
  .then(() => { document.body.dataset.charts = Object.keys(specs).length; })
  .catch(report);
