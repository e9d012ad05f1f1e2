// The Node entry of bppt: the wasm core read from this package's own bppt_bg.wasm and
// initialised on import, so `import { plan } from 'bppt'` is ready to call in Node.
import { readFile } from 'node:fs/promises';
import init from './bppt.js';

export * from './bppt.js';
// init again returns the instance already loaded.
export default init;

await init({ module_or_path: await readFile(new URL('./bppt_bg.wasm', import.meta.url)) });
