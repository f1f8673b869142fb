// The web viewer's page: loads the graph named by ?graph= (a path relative to the repository
// root, which is what the page's folder's parent serves), draws it every animation frame, and
// forwards input. Query parameters:
//   graph=graphs/water.ron   the graph (default graphs/water.ron)
//   base=URL                 where the graph's paths resolve (default: the page's parent folder)
//   size=WxH                 a fixed canvas size instead of the window's
//   time=SECONDS             start at this time, paused
//   report=URL               render one frame, then POST what the page shows (diagnostics,
//                            console, the output's pixels) to URL as JSON: for tests
//   then=reload              after the report, GET URL/continue, reload, and POST again to
//                            URL/after
import init, { start } from './pkg/tidegraph.js';

const params = new URLSearchParams(location.search);
const graph = params.get('graph') || 'graphs/water.ron';
const base = new URL(params.get('base') || '../', location.href).href;
const report = params.get('report');
const canvas = document.getElementById('canvas');
const diagnostics = document.getElementById('diagnostics');
const status = document.getElementById('status');

// What the console said, for the report.
const consoleLines = [];
for (const level of ['log', 'warn', 'error']) {
  const original = console[level].bind(console);
  console[level] = (...args) => {
    consoleLines.push({ level, text: args.map(String).join(' ') });
    original(...args);
  };
}

function show(text) {
  diagnostics.textContent = text || '';
}

async function post(body) {
  if (!report) return;
  body.graph = graph;
  body.diagnostics = diagnostics.textContent;
  body.console = consoleLines;
  await fetch(body.to || report, { method: 'POST', body: JSON.stringify(body) });
}

// Nothing fails without a word: an exception anywhere is shown and reported.
function fatal(e) {
  const text = `error: ${e && e.message ? e.message : e}`;
  console.error(text);
  show(text);
  status.textContent = 'failed';
  post({ ok: false, fatal: text });
}
window.addEventListener('error', (e) => fatal(e.error || e.message));
window.addEventListener('unhandledrejection', (e) => fatal(e.reason));

function base64(bytes) {
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s);
}

function sizeCanvas() {
  const size = params.get('size');
  if (size) {
    const [w, h] = size.split('x').map(Number);
    canvas.classList.add('fixed');
    canvas.width = w;
    canvas.height = h;
  } else {
    canvas.width = Math.max(1, Math.round(canvas.clientWidth * devicePixelRatio));
    canvas.height = Math.max(1, Math.round(canvas.clientHeight * devicePixelRatio));
  }
}

async function main() {
  sizeCanvas();
  await init();
  // A reporting page only reads frames back: headless Chromium cannot present a WebGPU canvas.
  const viewer = await start(canvas, graph, base, !report);
  console.log(`tidegraph: ${viewer.adapter()}`);
  show(viewer.error());
  const time = params.get('time');
  if (time !== null) {
    viewer.set_time(Number(time));
    viewer.set_paused(true);
  }

  if (report) {
    if (!viewer.running()) {
      await post({ ok: false, adapter: viewer.adapter() });
      return;
    }
    viewer.frame(0);
    const out = await viewer.read_output();
    // Shown in the canvas too, for screenshots.
    canvas.getContext('2d').putImageData(new ImageData(new Uint8ClampedArray(out.rgba), out.width, out.height), 0, 0);
    const gpu = viewer.take_gpu_errors();
    gpu.forEach((e) => console.error(`wgpu reported: ${e}`));
    await post({ ok: gpu.length === 0, adapter: viewer.adapter(), width: out.width, height: out.height,
      rgba: base64(out.rgba), gpu_errors: gpu });
    // then=reload: wait for the test to edit the files, reload, and report again (the frame
    // drawn after the reload, the diagnostics shown).
    if (params.get('then') === 'reload') {
      await fetch(`${report}/continue`);
      const swapped = await viewer.reload();
      show(viewer.error());
      viewer.frame(1000);
      const after = await viewer.read_output();
      await post({ ok: swapped, to: `${report}/after`, width: after.width, height: after.height,
        rgba: base64(after.rgba), gpu_errors: viewer.take_gpu_errors() });
    }
    return;
  }

  const reload = async () => {
    const swapped = await viewer.reload();
    show(viewer.error());
    if (swapped) console.log(`tidegraph: reloaded ${graph}`);
  };
  document.getElementById('reload').onclick = reload;
  document.getElementById('next').onclick = () => viewer.next_texture();
  let following = null;
  document.getElementById('follow').onchange = (e) => {
    clearInterval(following);
    following = e.target.checked ? setInterval(reload, 1000) : null;
  };
  let drag = null;
  canvas.onpointerdown = (e) => { drag = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); };
  canvas.onpointerup = () => { drag = null; };
  canvas.onpointermove = (e) => {
    if (!drag) return;
    viewer.drag(e.clientX - drag[0], e.clientY - drag[1]);
    drag = [e.clientX, e.clientY];
  };
  canvas.onwheel = (e) => { e.preventDefault(); viewer.zoom(-e.deltaY / 100); };
  let paused = time !== null;
  window.onkeydown = (e) => {
    if (e.key === 'Tab') { e.preventDefault(); viewer.next_texture(); }
    else if (e.key === ' ') { paused = !paused; viewer.set_paused(paused); }
    else if (e.key === 'r') viewer.reset_camera();
  };
  if (!params.get('size')) {
    new ResizeObserver(() => { sizeCanvas(); viewer.resize(canvas.width, canvas.height); }).observe(canvas);
  }
  const tick = (now) => {
    viewer.frame(now);
    const gpu = viewer.take_gpu_errors();
    if (gpu.length) show([viewer.error(), ...gpu.map((e) => `wgpu reported: ${e}`)].filter(Boolean).join('\n'));
    status.textContent = viewer.status() + (viewer.error() ? ' | RELOAD FAILED: last good frame' : '');
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}

main().catch(fatal);
