// Draws every chart of the page (the specs above) and records, for the tests and the reader,
// how many drew and what went wrong, including a mark drawn outside its plot area.
const errors = [];
function report(e) {
  errors.push(String(e));
  document.body.dataset.errors = errors.length;
  document.getElementById('errors').textContent = errors.join('\n');
}
window.addEventListener('error', (e) => report(e.message));

// The plot area a data mark belongs to: the background of the view item (a facet's cell, or
// the whole chart) that holds it.
function plotAreaOf(mark) {
  for (let g = mark.parentElement; g && g.tagName !== 'svg'; g = g.parentElement) {
    const background = g.querySelector(':scope > path.background');
    if (background) return background;
  }
  return null;
}

// Data marks (not text, axes or legends) must lie inside their plot area; a symbol may reach
// past the edge by its radius.
function marksOutside(id) {
  const slack = 6;
  let outside = 0;
  const marks = document.querySelectorAll(
      `#${id} g.role-mark:not(.mark-text) > path, #${id} g.role-mark:not(.mark-text) > line`);
  for (const mark of marks) {
    const area = plotAreaOf(mark);
    if (!area) continue;
    const m = mark.getBoundingClientRect(), a = area.getBoundingClientRect();
    if (m.width === 0 && m.height === 0) continue;
    if (m.left < a.left - slack || m.right > a.right + slack || m.top < a.top - slack ||
        m.bottom > a.bottom + slack) {
      ++outside;
    }
  }
  return outside;
}

Promise.all(Object.entries(specs).map(([id, spec]) =>
  vegaEmbed('#' + id, spec, {actions: false, renderer: 'svg'})))
  .then(() => {
    for (const id of Object.keys(specs)) {
      const n = marksOutside(id);
      if (n > 0) report(`${id}: ${n} marks drawn outside the plot area`);
    }
    document.body.dataset.charts = Object.keys(specs).length;
  })
  .catch(report);
