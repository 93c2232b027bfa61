// The run list on the page: one item per finished run (run-list.js), newest first, with
// its overlay switch, Re-fly and Download header. The page's actions come in `on`
// ({overlay(id, on), refly(id), download(id)}); drawn anew whenever the list changes.
import { runText } from './run-list.js';

function button(doc, text, label, action) {
  const b = doc.createElement('button');
  b.type = 'button';
  b.textContent = text;
  b.setAttribute('aria-label', label);
  b.addEventListener('click', action);
  return b;
}

// `root`: an element holding an <ol class="run-items"> and a <p class="run-note">.
export function renderRunList(root, runs, on) {
  const doc = root.ownerDocument;
  const items = root.querySelector('.run-items');
  items.replaceChildren();
  for (const run of runs.list()) {
    const text = runText(run);
    const li = doc.createElement('li');
    li.dataset.run = String(run.id);
    li.style.borderLeftColor = run.color;
    const title = doc.createElement('strong');
    title.textContent = text.title;
    const results = doc.createElement('p');
    results.textContent = text.results;
    const overlay = doc.createElement('label');
    const box = doc.createElement('input');
    box.type = 'checkbox';
    box.checked = run.overlay;
    box.setAttribute('aria-label', `Overlay run ${run.id}`);
    box.addEventListener('change', () => on.overlay(run.id, box.checked));
    overlay.append(box, ' overlay');
    const refly = button(doc, 'Re-fly', `Re-fly run ${run.id}`, () => on.refly(run.id));
    if (!run.checkpoint) refly.title = run.checkpointNote;
    const actions = doc.createElement('div');
    actions.className = 'buttons';
    actions.append(overlay, refly, button(doc, 'Download header', `Download the header of run ${run.id}`, () => on.download(run.id)));
    li.append(title, results, actions);
    items.appendChild(li);
  }
  const note = root.querySelector('.run-note');
  note.textContent = runs.size === 0
    ? 'Finished runs are listed here: overlay their curves, fly one again or download its header again.'
    : runs.dropped > 0 ? `${runs.dropped} earlier run${runs.dropped === 1 ? ' is' : 's are'} no longer listed: the list keeps the last ${runs.maxRuns}.` : '';
}
