// A static server for the browser tests: serves www/ (following the www/maps symlink) on a
// free port of 127.0.0.1, with the MIME types the page needs.
import { createServer } from 'node:http';
import { readFile, stat } from 'node:fs/promises';
import { extname, join, normalize, resolve } from 'node:path';

export const WWW = resolve(new URL('../../www', import.meta.url).pathname);

const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.json': 'application/json', '.wasm': 'application/wasm',
  '.png': 'image/png', '.jpg': 'image/jpeg', '.jpeg': 'image/jpeg', '.svg': 'image/svg+xml', '.webp': 'image/webp',
};

/**
 * Starts the server; resolves to `{url, close()}`. `mounts` maps URL prefixes to extra
 * directories (test fixtures); `manifestExtra` entries are appended to maps/index.json.
 */
export function startServer({ root = WWW, mounts = {}, manifestExtra = [] } = {}) {
  const server = createServer(async (req, res) => {
    try {
      const path = decodeURIComponent(new URL(req.url, 'http://x').pathname);
      const prefix = Object.keys(mounts).find((p) => path.startsWith(p));
      const base = prefix ? mounts[prefix] : root;
      let file = normalize(join(base, prefix ? path.slice(prefix.length) : path));
      if (!file.startsWith(base)) throw Object.assign(new Error('outside'), { code: 'ENOENT' });
      if ((await stat(file)).isDirectory()) file = join(file, 'index.html');
      let body = await readFile(file);
      if (path === '/maps/index.json' && manifestExtra.length) body = JSON.stringify([...JSON.parse(body), ...manifestExtra]);
      res.writeHead(200, { 'content-type': TYPES[extname(file)] || 'application/octet-stream', 'cache-control': 'no-store' });
      res.end(body);
    } catch {
      res.writeHead(404, { 'content-type': 'text/plain' });
      res.end('not found');
    }
  });
  return new Promise((ok) => server.listen(0, '127.0.0.1', () => {
    const { port } = server.address();
    ok({ url: `http://127.0.0.1:${port}/`, close: () => new Promise((done) => server.close(done)) });
  }));
}
