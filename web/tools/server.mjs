// A small static server for the built page, on the loopback interface only. It sends the
// cross-origin isolation headers (COOP/COEP), so the page may use SharedArrayBuffer and
// the pthreads build of the trainer when there is one. No request can stop it: every
// URL, method and header gets an HTTP answer (CONNECT and upgrades too), and a failure
// inside the handler a 500. It serves files under its root only: a link inside the root
// that leads out of it is not followed.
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

const LOOPBACK = new Set(['127.0.0.1', '::1', 'localhost']);

function serve(base, realBase, isolate, req, res) {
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
  // A NUL byte makes every fs call throw synchronously.
  if (name.includes('\0')) {
    res.writeHead(400, headers).end('bad request');
    return;
  }
  if (name.endsWith('/')) name += 'index.html';
  const file = path.resolve(base, `.${name}`);
  if (file !== base && !file.startsWith(base + path.sep)) {
    res.writeHead(403, headers).end('forbidden');
    return;
  }
  const notFound = () => res.writeHead(404, { ...headers, 'Content-Type': 'text/plain' }).end('not found');
  fs.realpath(file, (linkErr, real) => {
    if (linkErr) return notFound();
    if (real !== realBase && !real.startsWith(realBase + path.sep)) {
      res.writeHead(403, headers).end('forbidden');
      return;
    }
    send(real, headers, req, res, notFound);
  });
}

function send(file, headers, req, res, notFound) {
  fs.stat(file, (err, st) => {
    if (err || !st.isFile()) return notFound();
    res.writeHead(200, {
      ...headers,
      'Content-Type': TYPES[path.extname(file)] || 'application/octet-stream',
      'Content-Length': st.size,
    });
    if (req.method === 'HEAD') res.end();
    else {
      // The file may vanish or be unreadable after the stat: end the response, not the server.
      const stream = fs.createReadStream(file);
      stream.on('error', () => res.destroy());
      stream.pipe(res);
    }
  });
}

export function startServer({ root, port = 8080, host = '127.0.0.1', tries = 20, isolate = true } = {}) {
  if (!LOOPBACK.has(host)) return Promise.reject(new Error(`the page server listens on the loopback interface only, not ${host}`));
  const base = path.resolve(root);
  let realBase;
  try {
    realBase = fs.realpathSync(base);
  } catch (e) {
    return Promise.reject(new Error(`the page server's root ${base} cannot be served: ${e.message}`));
  }
  const server = http.createServer((req, res) => {
    try {
      serve(base, realBase, isolate, req, res);
    } catch {
      if (!res.headersSent) res.writeHead(500).end('internal error');
      else res.destroy();
    }
  });
  // Without these listeners Node closes a CONNECT or Upgrade request's socket unanswered.
  const refuse = (req, socket) => socket.end('HTTP/1.1 405 Method Not Allowed\r\nConnection: close\r\n\r\n');
  server.on('connect', refuse);
  server.on('upgrade', refuse);
  server.on('clientError', (err, socket) => {
    if (socket.writable) socket.end('HTTP/1.1 400 Bad Request\r\nConnection: close\r\n\r\n');
    else socket.destroy();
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
