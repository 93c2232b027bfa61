// A small static server for the built page, on the loopback interface only. It sends the
// cross-origin isolation headers (COOP/COEP), so the page may use SharedArrayBuffer and
// the pthreads build of the trainer when there is one.
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.wasm': 'application/wasm',
  '.map': 'application/json',
  '.png': 'image/png',
  '.json': 'application/json',
};

export function startServer({ root, port = 8080, host = '127.0.0.1', tries = 20, isolate = true } = {}) {
  const base = path.resolve(root);
  const server = http.createServer((req, res) => {
    const headers = { 'Cache-Control': 'no-cache', 'X-Content-Type-Options': 'nosniff' };
    if (isolate) {
      headers['Cross-Origin-Opener-Policy'] = 'same-origin';
      headers['Cross-Origin-Embedder-Policy'] = 'require-corp';
      headers['Cross-Origin-Resource-Policy'] = 'same-origin';
    }
    if (req.method !== 'GET' && req.method !== 'HEAD') {
      res.writeHead(405, headers).end();
      return;
    }
    let name;
    try {
      name = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    } catch {
      res.writeHead(400, headers).end('bad request');
      return;
    }
    if (name.endsWith('/')) name += 'index.html';
    const file = path.resolve(base, `.${name}`);
    if (file !== base && !file.startsWith(base + path.sep)) {
      res.writeHead(403, headers).end('forbidden');
      return;
    }
    fs.stat(file, (err, st) => {
      if (err || !st.isFile()) {
        res.writeHead(404, { ...headers, 'Content-Type': 'text/plain' }).end('not found');
        return;
      }
      res.writeHead(200, {
        ...headers,
        'Content-Type': TYPES[path.extname(file)] || 'application/octet-stream',
        'Content-Length': st.size,
      });
      if (req.method === 'HEAD') res.end();
      else fs.createReadStream(file).pipe(res);
    });
  });
  return new Promise((resolve, reject) => {
    let attempt = 0;
    const listen = (p) => {
      server.once('error', (e) => {
        if (e.code === 'EADDRINUSE' && attempt++ < tries && port !== 0) listen(p + 1);
        else reject(e);
      });
      server.listen(p, host, () => {
        const { port: actual } = server.address();
        resolve({ server, url: `http://${host === '127.0.0.1' ? 'localhost' : host}:${actual}/`, port: actual });
      });
    };
    listen(port);
  });
}
