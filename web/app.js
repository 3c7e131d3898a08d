// The page of `shapeprint serve`: search by upload, the collection's map, its duplicates; every
// figure comes from the JSON API (docs/http.md).
import { ShapeViewer } from './viewer.js';

const $ = (id) => document.getElementById(id);
const viewer = new ShapeViewer($('viewer-canvas'));
let lastQuery = null;  // the answer of /api/query the cards were made from

function element(tag, attributes = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) {
    if (k === 'className') e.className = v;
    else if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  e.append(...children);
  return e;
}

function showError(message) {
  const box = $('error');
  box.textContent = message;
  box.hidden = !message;
}

async function getJson(url, options) {
  const response = await fetch(url, options);
  const body = await response.json().catch(() => ({ error: `${response.status} ${response.statusText}` }));
  if (!response.ok) throw new Error(body.error || `${response.status} ${response.statusText}`);
  return body;
}

const thumbnailUrl = (name, size = 240) =>
  `api/shapes/${encodeURIComponent(name)}/thumbnail.png?size=${size}`;
const fixed = (x, digits = 3) => (x === undefined || x === null ? '–' : Number(x).toFixed(digits));

// ---- views -------------------------------------------------------------------------------------

const views = { search: $('search-view'), map: $('map-view'), duplicates: $('duplicates-view') };
function selectView(name) {
  for (const [key, section] of Object.entries(views)) {
    section.hidden = key !== name;
    $(`tab-${key}`).setAttribute('aria-selected', String(key === name));
  }
  if (name === 'map') drawMap();
  if (name === 'duplicates' && !$('duplicate-groups').childElementCount) listDuplicates();
}
for (const name of Object.keys(views)) $(`tab-${name}`).addEventListener('click', () => selectView(name));

// ---- search ------------------------------------------------------------------------------------

/// POSTs the form with upload progress (fetch reports none), then waits for the answer.
function postWithProgress(url, form) {
  return new Promise((resolve, reject) => {
    const request = new XMLHttpRequest();
    request.open('POST', url);
    request.responseType = 'json';
    request.upload.onprogress = (e) => {
      if (e.lengthComputable) setProgress(e.loaded / e.total, `uploading ${Math.round(100 * e.loaded / e.total)} %`);
    };
    request.upload.onload = () => setProgress(null, 'fingerprinting and searching…');
    request.onload = () => {
      const body = request.response || {};
      if (request.status >= 200 && request.status < 300) resolve(body);
      else reject(new Error(body.error || `${request.status} ${request.statusText}`));
    };
    request.onerror = () => reject(new Error('the server could not be reached'));
    request.send(form);
  });
}

function setProgress(fraction, text) {
  $('progress').hidden = text === undefined;
  const bar = $('progress-bar');
  if (fraction === null) bar.removeAttribute('value'); else if (fraction !== undefined) bar.value = fraction;
  $('progress-text').textContent = text || '';
}

async function search(form, what) {
  showError('');
  $('results').replaceChildren();
  $('query-summary').textContent = '';
  setProgress(0, `sending ${what}…`);
  try {
    const answer = await postWithProgress('api/query', form);
    lastQuery = answer;
    showResults(answer);
  } catch (e) {
    showError(e.message);
  } finally {
    setProgress(undefined);
  }
}

function searchFile(file) {
  const form = new FormData();
  form.append('file', file, file.name);
  form.append('top', '12');
  search(form, file.name);
}

function searchName(name) {
  selectView('search');
  const form = new FormData();
  form.append('name', name);
  form.append('top', '12');
  search(form, name);
}

function showResults(answer) {
  $('query-summary').textContent =
    `${answer.query.name}: ${answer.results.length} results of ${answer.compared} ` +
    `${answer.used_index ? 'LSH candidates' : 'stored shapes'} compared`;
  const list = $('results');
  answer.results.forEach((r, i) => {
    const card = element('button', { type: 'button', className: 'card', 'data-name': r.name,
                                      'aria-label': `${i + 1}: ${r.name}, resemblance ${fixed(r.resemblance)}; open in 3-D` },
      element('img', { src: thumbnailUrl(r.name), alt: `thumbnail of ${r.name}`, loading: 'lazy' }),
      element('span', { className: 'name', text: `${i + 1}. ${r.name}` }),
      element('span', { className: 'label', text: r.label || 'no label' }),
      element('span', { className: 'scores',
                        text: `resemblance ${fixed(r.resemblance)} · verified ${fixed(r.verified)}` }));
    card.addEventListener('click', () => openViewer(r));
    list.append(element('li', {}, card));
  });
}

const dropZone = $('drop-zone');
$('file-input').addEventListener('change', (e) => { if (e.target.files[0]) searchFile(e.target.files[0]); });
dropZone.addEventListener('dragover', (e) => { e.preventDefault(); dropZone.classList.add('dragging'); });
dropZone.addEventListener('dragleave', () => dropZone.classList.remove('dragging'));
dropZone.addEventListener('drop', (e) => {
  e.preventDefault();
  dropZone.classList.remove('dragging');
  if (e.dataTransfer.files[0]) searchFile(e.dataTransfer.files[0]);
});

// ---- 3-D view ----------------------------------------------------------------------------------

let openedFrom = null;
async function openViewer(result) {
  openedFrom = document.activeElement;
  $('viewer').hidden = false;
  $('viewer-title').textContent = `${lastQuery.query.name} and ${result.name}`;
  $('viewer-caption').textContent =
    `resemblance ${fixed(result.resemblance)}, verified ${fixed(result.verified)}` +
    (result.transform === undefined ? ' (the store keeps no locations: no pose)'
      : result.transform ? ' (the query in the pose its matched shingles verify)'
        : ' (too little verified for a pose: the query where its file puts it)');
  $('viewer-close').focus();
  try {
    const surface = await getJson(`api/shapes/${encodeURIComponent(result.name)}/surface`);
    await viewer.show([
      { points: surface.points, motion: null, colour: 0x8a93a3, size: 0.012 },
      { points: lastQuery.query.points, motion: result.transform || null, colour: 0x2f6fd6, size: 0.012 },
      { points: result.matched || [], motion: null, colour: 0xf08a00, size: 0.03 },
    ]);
    $('viewer-canvas').dataset.ready = 'true';
  } catch (e) {
    $('viewer-caption').textContent = e.message.includes('import') || e.message.includes('module')
      ? 'three.js is not installed beside the page (scripts/install-deps.sh): no 3-D view'
      : `no 3-D view: ${e.message}`;
  }
}

function closeViewer() {
  viewer.clear();
  delete $('viewer-canvas').dataset.ready;
  $('viewer').hidden = true;
  if (openedFrom) openedFrom.focus();
}
$('viewer-close').addEventListener('click', closeViewer);
document.addEventListener('keydown', (e) => { if (e.key === 'Escape' && !$('viewer').hidden) closeViewer(); });

// ---- map ---------------------------------------------------------------------------------------

const palette = ['#2f6fd6', '#c4580c', '#2a9d55', '#a23cb8', '#c9a100', '#0f9bb0', '#d6336c',
                 '#5c6b00', '#7a4b2a', '#4b5bd6'];
let mapDrawn = false;
async function drawMap() {
  if (mapDrawn) return;
  const plot = $('map-plot');
  try {
    const map = await getJson('api/map');
    const xs = map.shapes.map((s) => s.x), ys = map.shapes.map((s) => s.y);
    const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
    const span = Math.max(x1 - x0, y1 - y0, 1e-9);
    const ns = 'http://www.w3.org/2000/svg';
    const svg = document.createElementNS(ns, 'svg');
    svg.setAttribute('viewBox', '-0.05 -0.05 1.1 1.1');
    svg.setAttribute('role', 'group');
    svg.setAttribute('aria-label', `map of ${map.shapes.length} shapes`);
    const labels = [...new Set(map.shapes.map((s) => s.label))];
    for (const s of map.shapes) {
      const c = document.createElementNS(ns, 'circle');
      c.setAttribute('cx', String((s.x - x0) / span));
      c.setAttribute('cy', String(1 - (s.y - y0) / span));
      c.setAttribute('r', '0.012');
      c.setAttribute('fill', palette[labels.indexOf(s.label) % palette.length]);
      c.setAttribute('tabindex', '0');
      c.setAttribute('role', 'button');
      c.setAttribute('aria-label', `${s.name}${s.label ? ` (${s.label})` : ''}: search with it`);
      c.dataset.name = s.name;
      const title = document.createElementNS(ns, 'title');
      title.textContent = `${s.name}${s.label ? ` (${s.label})` : ''}`;
      c.append(title);
      c.addEventListener('click', () => searchName(s.name));
      c.addEventListener('keydown', (e) => { if (e.key === 'Enter' || e.key === ' ') { e.preventDefault(); searchName(s.name); } });
      svg.append(c);
    }
    plot.replaceChildren(svg);
    $('map-legend').textContent = labels.length > 1
      ? `${map.shapes.length} shapes; colours: ${labels.map((l) => l || 'no label').join(', ')}`
      : `${map.shapes.length} shapes`;
    mapDrawn = true;
  } catch (e) {
    showError(e.message);
  }
}

// ---- duplicates --------------------------------------------------------------------------------

async function listDuplicates() {
  showError('');
  const min = $('duplicates-min').value;
  $('duplicates-summary').textContent = 'joining the store…';
  try {
    const d = await getJson(`api/duplicates?min=${encodeURIComponent(min)}`);
    $('duplicates-summary').textContent =
      `${d.groups.length} groups of related shapes (${d.pairs.length} pairs) at verified resemblance ≥ ${min}; ` +
      `${d.candidate_pairs} candidate pairs compared`;
    const relation = new Map(d.pairs.map((p) => [`${p.a}\n${p.b}`, p]));
    $('duplicate-groups').replaceChildren(...d.groups.map((g) => {
      const first = g.members[0];
      const members = g.members.map((name) => {
        const p = relation.get(`${first}\n${name}`) || relation.get(`${name}\n${first}`);
        const note = p ? `${p.relation}, verified ${fixed(p.verified)}` : (name === first ? 'first' : '');
        return element('li', {}, element('img', { src: thumbnailUrl(name, 160), alt: `thumbnail of ${name}`, loading: 'lazy' }),
                       element('div', { text: name }), element('small', { text: note }));
      });
      return element('li', { className: 'group' }, element('ul', { className: 'group-members' }, ...members));
    }));
  } catch (e) {
    $('duplicates-summary').textContent = '';
    showError(e.message);
  }
}
$('duplicates-form').addEventListener('submit', (e) => { e.preventDefault(); listDuplicates(); });

// ---- start -------------------------------------------------------------------------------------

getJson('api/shapes?limit=1')
  .then((s) => { $('store-summary').textContent = `${s.total} shapes in the collection`; })
  .catch((e) => showError(e.message));
