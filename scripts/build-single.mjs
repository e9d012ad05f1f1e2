// Builds dist/bppt.html: the whole planner in one self-contained file that works when opened
// from file:// (for course material): the wasm core inlined as base64 (no-modules build), the
// page's ES modules and its worker bundled by esbuild into classic scripts, the CSS inlined,
// and the map collection with its photos embedded.
//
//   node scripts/build-single.mjs          (scripts/build-single.sh runs set-up first)
import { build } from 'esbuild';
import { execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync, writeFileSync, existsSync, statSync } from 'node:fs';
import { join, dirname, extname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const WWW = join(ROOT, 'www');
const OUT_DIR = join(ROOT, 'dist');
const PKG_NOMOD = join(ROOT, 'target', 'pkg-no-modules');
const IMAGE_TYPES = { '.png': 'image/png', '.jpg': 'image/jpeg', '.jpeg': 'image/jpeg', '.webp': 'image/webp' };

function sh(cmd, args) {
  execFileSync(cmd, args, { cwd: ROOT, stdio: ['ignore', 'ignore', 'inherit'] });
}

// 1. The core as a no-modules build (a global `wasm_bindgen`), optimised like the page's.
sh('wasm-pack', ['build', '--release', '--target', 'no-modules', '--out-dir', PKG_NOMOD, '--out-name', 'bppt', '--no-typescript', '--no-pack']);
const wasmPath = join(PKG_NOMOD, 'bppt_bg.wasm');
const wasmOpt = join(ROOT, 'node_modules', '.bin', 'wasm-opt');
if (existsSync(wasmOpt)) {
  sh(wasmOpt, ['-O3', '--enable-bulk-memory', '--enable-nontrapping-float-to-int', '--enable-sign-ext', '--enable-mutable-globals', wasmPath, '-o', wasmPath]);
}
const glue = readFileSync(join(PKG_NOMOD, 'bppt.js'), 'utf8');
const wasmBase64 = readFileSync(wasmPath).toString('base64');

// 2. The names the ES build exports, so the shim offers the same module to the page's code.
const esGlue = readFileSync(join(WWW, 'pkg', 'bppt.js'), 'utf8');
const names = [...esGlue.matchAll(/^export function (\w+)/gm)].map((m) => m[1]);
if (!names.includes('plan')) throw new Error('www/pkg/bppt.js does not export plan: run scripts/build-wasm.sh first');
const shim = `
// The no-modules glue declares \`let wasm_bindgen\`: a global binding, not a property of globalThis.
const B = wasm_bindgen;
let ready = null;
export default function init() {
  if (!ready) {
    const text = atob(globalThis.BPPT_WASM_BASE64);
    const bytes = new Uint8Array(text.length);
    for (let i = 0; i < text.length; i++) bytes[i] = text.charCodeAt(i);
    B.initSync({ module: bytes });
    ready = Promise.resolve();
  }
  return ready;
}
${names.map((n) => `export const ${n} = (...a) => B.${n}(...a);`).join('\n')}
`;
const shimPlugin = {
  name: 'bppt-wasm-shim',
  setup(b) {
    b.onResolve({ filter: /pkg\/bppt\.js$/ }, () => ({ path: 'bppt-shim', namespace: 'shim' }));
    b.onLoad({ filter: /.*/, namespace: 'shim' }, () => ({ contents: shim, loader: 'js' }));
  },
};

async function bundle(entry) {
  const r = await build({
    entryPoints: [join(WWW, 'js', entry)],
    bundle: true,
    format: 'iife',
    write: false,
    minify: true,
    target: 'es2020',
    plugins: [shimPlugin],
    define: { 'import.meta.url': '"file:///bppt-single/"' },
    logLevel: 'error',
  });
  return r.outputFiles[0].text;
}

const workerCode = await bundle('worker.js');
const mainCode = await bundle('main.js');

// 3. The map collection and the photos it refers to, by the path the page asks for.
const files = {};
const manifestPath = join(WWW, 'maps', 'index.json');
const manifest = JSON.parse(readFileSync(manifestPath, 'utf8'));
files['maps/index.json'] = manifest;
for (const entry of manifest) {
  const mapPath = join(WWW, 'maps', entry.file);
  const map = JSON.parse(readFileSync(mapPath, 'utf8'));
  files[`maps/${entry.file}`] = map;
  const img = map.background?.image;
  if (img && !/^(data:|https?:)/.test(img)) {
    const imgPath = join(dirname(mapPath), img);
    const type = IMAGE_TYPES[extname(imgPath).toLowerCase()];
    if (type && existsSync(imgPath)) {
      const rel = `maps/${join(dirname(entry.file), img).replace(/^\.\//, '')}`;
      files[rel] = `data:${type};base64,${readFileSync(imgPath).toString('base64')}`;
    }
  }
}

// 4. One HTML file: classic scripts only (file:// refuses module scripts and fetches).
const safe = (js) => js.replace(/<\/script/gi, '<\\/script');
// The wasm travels once: the page hands its base64 to the worker it builds from these parts.
const boot = `globalThis.BPPT_WASM_BASE64 = ${JSON.stringify(wasmBase64)};
globalThis.BPPT_SINGLE = { workerParts: [${JSON.stringify(glue)}, ${JSON.stringify(workerCode)}], files: ${JSON.stringify(files)} };`;
let html = readFileSync(join(WWW, 'index.html'), 'utf8');
const css = readFileSync(join(WWW, 'css', 'app.css'), 'utf8');
const cssTag = /<link rel="stylesheet" href="css\/app\.css">/;
const mainTag = /<script type="module" src="js\/main\.js"[^>]*><\/script>/;
const iconTag = '<link rel="icon" href="data:,">';
if (!cssTag.test(html) || !mainTag.test(html) || !html.includes(iconTag)) throw new Error('www/index.html no longer has the stylesheet link or main script tag this build replaces');
html = html.replace(cssTag, () => `<style>\n${css}\n</style>`);
// The core and the embedded files come first, so the page's own start-up checks see them.
html = html.replace(iconTag, () => `${iconTag}\n<script>\n${safe(glue)}\n</script>\n<script>\n${safe(boot)}\n</script>`);
html = html.replace(mainTag, () => '');
html = html.replace('</body>', () => `<script>\n${safe(mainCode)}\n</script>\n</body>`);
mkdirSync(OUT_DIR, { recursive: true });
const out = join(OUT_DIR, 'bppt.html');
writeFileSync(out, html);
console.log(`[build-single] ${out}: ${statSync(out).size} bytes (wasm ${statSync(wasmPath).size} bytes, ${manifest.length} maps)`);
