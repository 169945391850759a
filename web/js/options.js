// Step 1: the file and the bind options, with `aiw bind`'s defaults and limits shown next to each field
// and checked before anything is sent (the server checks them again and its word is final).

// name: the query parameter of POST /v1/binds (`aiw bind`'s option without the dashes); the
// resolution's ceiling is the server's --max-resolution (1024 unless it says otherwise).
export const OPTIONS = [
  { name: 'resolution', cli: '--resolution', def: 256, min: 8, max: 1024, integer: true },
  { name: 'max-influences', cli: '--max-influences', def: 4, min: 1, max: 8, integer: true },
  { name: 'alpha', cli: '--alpha', def: 0.7, min: 0, max: 1 },
  { name: 'prune', cli: '--prune', def: 0.1, min: 0, max: 0.99 },
  { name: 'chain-handover', cli: '--chain-handover', def: 0.75, min: 0, max: 1 },
];

const $ = (id) => document.getElementById(id);
const input = (o) => $(`opt-${o.name}`);

// The server's own ceiling for the resolution (`aiw serve --max-resolution`), when it tells one.
export function setMaxResolution(max) {
  if (!(max >= 8)) return;
  OPTIONS[0].max = max;
  showLimits();
}

function showLimits() {
  for (const o of OPTIONS) {
    const el = input(o);
    el.min = o.min; el.max = o.max;
    if (el.value === '') el.value = o.def;
    document.querySelector(`.limits[data-for="${o.name}"]`).textContent =
      `default ${o.def}, ${o.min}–${o.max}${o.name === 'resolution' ? ' on this server' : ''} (${o.cli})`;
  }
}

// The picked OBJ files under the paths the manifest names them by ({path: File}), matched by file name
// (picked files the manifest does not name are left out); throws an Error naming the meshes the
// manifest needs that were not picked.
export function matchManifestMeshes(manifestText, files) {
  const paths = [...new Set([...manifestText.matchAll(/"([^"\\]*\.obj)"/gi)].map((m) => m[1]))];
  const byName = new Map(files.map((f) => [f.name, f]));
  const out = {}, missing = [];
  for (const p of paths) {
    const f = byName.get(p.split('/').pop());
    if (f) out[p] = f; else missing.push(p.split('/').pop());
  }
  if (missing.length)
    throw new Error(`the manifest names ${missing.length} mesh${missing.length > 1 ? 'es' : ''} not picked: ${missing.slice(0, 5).join(', ')}${missing.length > 5 ? ', …' : ''}; pick them too`);
  return out;
}

// Reads the form: {file, options, anatomy} or throws an Error whose message says what to change.
export async function readForm() {
  const file = $('model-file').files[0];
  if (!file) throw new Error('Pick a .glb file first (drop it on the box or click it).');
  const options = {};
  for (const o of OPTIONS) {
    const raw = input(o).value.trim(), v = Number(raw);
    if (raw === '' || !Number.isFinite(v) || (o.integer && !Number.isInteger(v)) || v < o.min || v > o.max)
      throw new Error(`${o.cli}: ${raw || '(empty)'} is not ${o.integer ? 'a whole number' : 'a number'} in [${o.min}, ${o.max}]`);
    options[o.name] = v;
  }
  const weights = $('opt-weights').value;  // aiw bind --weights; auto is the server's default
  if (weights !== 'auto') options.weights = weights;
  if (!$('opt-visibility').checked) options.visibility = false;  // aiw bind --visibility off
  const mode = document.querySelector('input[name="anatomy"]:checked').value;
  let anatomy = null;
  if (mode === 'auto') options.anatomy = 'auto';
  if (mode === 'manifest') {
    const manifest = $('anatomy-manifest').files[0];
    if (!manifest) throw new Error('Anatomy "manifest": pick the manifest (.json) and the meshes it names.');
    anatomy = { manifest, meshFiles: matchManifestMeshes(await manifest.text(), [...$('anatomy-meshes').files]) };
  }
  return { file, options, anatomy };
}

export function initForm(onSubmit) {
  showLimits();
  const zone = $('drop-zone'), fileInput = $('model-file');
  const showName = () => { const f = fileInput.files[0]; $('model-name').textContent = f ? `${f.name} (${(f.size / 1048576).toFixed(2)} MiB)` : ''; };
  fileInput.addEventListener('change', showName);
  zone.addEventListener('dragover', (e) => { e.preventDefault(); zone.classList.add('over'); });
  zone.addEventListener('dragleave', () => zone.classList.remove('over'));
  zone.addEventListener('drop', (e) => {
    e.preventDefault();
    zone.classList.remove('over');
    if (e.dataTransfer.files.length) { fileInput.files = e.dataTransfer.files; showName(); }
  });
  for (const r of document.querySelectorAll('input[name="anatomy"]'))
    r.addEventListener('change', () => { $('manifest-files').hidden = r.value !== 'manifest' || !r.checked; });
  $('upload-form').addEventListener('submit', async (e) => {
    e.preventDefault();
    const err = $('form-error');
    err.hidden = true;
    let form;
    try { form = await readForm(); } catch (x) { err.textContent = x.message; err.hidden = false; return; }
    onSubmit(form);
  });
}

export function showFormError(message) {
  const err = $('form-error');
  err.textContent = message;
  err.hidden = !message;
}
