// Step 2: a job's progress, warnings and errors as the service reports them (GET /v1/binds/{id}), the
// error in the CLI's words with what to do about it, and the polling that keeps it live.
import { bindStatus } from './api.js';

const $ = (id) => document.getElementById(id);
const POLL_MS = 400;

// What to do about an error, by the service's HTTP status or a failed job's error code. The message
// itself (the CLI's) names the file and object; this line says which knob to turn.
export function whatToDo(err) {
  const code = err.code || '';
  switch (err.status) {
    case 0: return 'Check that `aiw serve` is running and reachable from this browser, then reload the page.';
    case 400: return 'Change the option named above; each field shows its default and limits.';
    case 401: case 403: return 'Enter the server\'s bearer token (ask whoever runs it; it is in its --token-file).';
    case 404: return 'The server no longer has this job (results are kept for its --result-ttl, and ids are only valid on the server that made them). Upload the file again.';
    case 413: return 'The file is larger than this server accepts (aiw serve --max-upload-mib). Make it smaller (fewer triangles, smaller textures) or ask for a larger limit.';
    case 415: return 'Upload a binary glTF (.glb). A .gltf with separate .bin and textures can be packed into one .glb by any glTF exporter.';
    case 422: return 'The file cannot be bound as it is: fix what the message names in your DCC tool, export again and upload.';
    case 429: return `The server's queue is full. Try again${err.retryAfter ? ` in ${err.retryAfter} s` : ' in a moment'}.`;
    case 507: return 'The grid does not fit the device: start again with a resolution at or below the largest the message names.';
    default: break;
  }
  if (/input|glb|gltf|manifest/.test(code)) return 'Fix what the message names in the file, export again and upload.';
  if (/bind/.test(code)) return 'The file is well formed but cannot be bound: check the joints it names (--include-joints / --exclude-joints on the command line), or add the missing geometry.';
  if (/device|memory/.test(code)) return 'Lower the resolution, or try again when the server is less busy.';
  if (/timeout/.test(code)) return 'The bind took longer than the server allows (aiw serve --job-timeout): lower the resolution.';
  if (/cancel/.test(code)) return 'The job was cancelled. Upload the file again to bind it.';
  if (code === 'worker_lost') return 'The machines that ran it were lost several times while binding it: try a lower resolution, and tell whoever runs the server.';
  if (code === 'output') return 'The server could not store the result (disk full?): tell whoever runs it, and try again later.';
  return err.status >= 500 || /internal/.test(code) ? 'This is a bug in aiw: report it with the file if you can.' : '';
}

export function showError(err) {
  const box = $('job-error');
  if (!err) { box.hidden = true; return; }
  box.querySelector('.error-message').textContent = err.message;
  box.querySelector('.error-todo').textContent = whatToDo(err);
  box.dataset.code = err.code || '';
  box.hidden = false;
}

function describeStage(s) {
  if (s.status === 'queued') return s.position ? `waiting in the queue: position ${s.position}` : 'waiting in the queue';
  if (s.status === 'running') return s.stage ? `${s.stage}${s.fraction > 0 ? ` — ${Math.round(100 * s.fraction)}%` : ''}` : 'starting';
  if (s.status === 'done') {
    const total = s.timings && (s.timings.bind_seconds ?? s.timings.running_seconds);
    return total !== undefined ? `bound in ${Number(total).toFixed(1)} s` : 'bound';
  }
  if (s.stage) return `${s.status} during ${s.stage}${s.fraction > 0 ? ` at ${Math.round(100 * s.fraction)}%` : ''}`;
  return s.status;
}

// Shows one status answer; returns true when the job will not change any more.
export function showStatus(s) {
  $('step-job').hidden = false;
  $('job-status').textContent = s.status;
  $('job-status').dataset.status = s.status;
  $('job-stage').textContent = describeStage(s);
  const bar = $('job-progress');
  bar.value = s.status === 'done' ? 1 : s.status === 'running' ? Number(s.fraction) || 0 : 0;
  if (s.status === 'running' && !(s.fraction > 0)) bar.removeAttribute('value');
  const opts = s.options || {};
  const shownOpts = ['resolution', 'weights', 'max-influences', 'alpha', 'prune', 'neighbors'].filter((k) => k in opts).map((k) => `${k} ${opts[k]}`);
  if (s.anatomy) shownOpts.push('anatomy: manifest');
  else if (opts.anatomy === 'auto') shownOpts.push('anatomy: auto (fitted)');
  $('job-options').textContent = shownOpts.join(' · ');
  const warnings = s.warnings || [];
  const ul = $('job-warnings');
  ul.replaceChildren(...warnings.map((w) => Object.assign(document.createElement('li'), { textContent: `warning: ${w}` })));
  ul.hidden = warnings.length === 0;
  if (s.status === 'failed' && s.error) showError({ status: null, ...s.error });
  else if (s.status === 'cancelled') showError({ code: 'cancelled', message: 'aiw: the job was cancelled' });
  else showError(null);
  $('job-cancel').hidden = !(s.status === 'queued' || s.status === 'running');
  return !(s.status === 'queued' || s.status === 'running');
}

// Polls the job until it stops changing; onUpdate(status) after each answer, onError(ApiError).
// Returns a function that stops the polling.
export function watchJob(id, onUpdate, onError) {
  let stopped = false, timer = null;
  const poll = async () => {
    if (stopped) return;
    try {
      const s = await bindStatus(id);
      if (stopped) return;
      const final = onUpdate(s);
      if (!final) timer = setTimeout(poll, POLL_MS);
    } catch (e) {
      if (!stopped) onError(e);
    }
  };
  poll();
  return () => { stopped = true; clearTimeout(timer); };
}
