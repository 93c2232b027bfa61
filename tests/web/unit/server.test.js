// The page server answers every request with an HTTP status and keeps running; it only
// listens on the loopback interface.
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';

import { startServer } from '../../../web/tools/server.mjs';

let root;
let server;
let port;

// Sends raw bytes and resolves with the status line's code (or 'closed'). The socket is
// not half-closed: the server ends the connection (Connection: close, or a bad request).
function raw(bytes) {
  return new Promise((resolve, reject) => {
    const socket = net.connect(port, '127.0.0.1');
    let reply = '';
    socket.on('data', (d) => {
      reply += d.toString('latin1');
    });
    socket.on('error', reject);
    socket.on('close', () => {
      const m = /^HTTP\/1\.[01] (\d{3})/.exec(reply);
      resolve(m ? Number(m[1]) : 'closed');
    });
    socket.write(bytes);
  });
}

const get = (target, extra = '') => raw(`GET ${target} HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n${extra}\r\n`);

beforeAll(async () => {
  root = fs.mkdtempSync(path.join(os.tmpdir(), 'rotorlab-server-'));
  fs.writeFileSync(path.join(root, 'index.html'), '<p>hi</p>');
  ({ server, port } = await startServer({ root, port: 0 }));
});

afterAll(() => {
  server.close();
  fs.rmSync(root, { recursive: true, force: true });
});

describe('page server', () => {
  test('a NUL byte in the path is a 400, and the server keeps serving', async () => {
    expect(await get('/%00')).toBe(400);
    expect(await get('/index.html%00.js')).toBe(400);
    expect(await get('/')).toBe(200);
  });

  test('any URL, method or header gets an HTTP status', async () => {
    const cases = [
      get('/%'),
      get('/%E0%A4%A'),
      get('/../../etc/passwd'),
      get('/..%2f..%2fetc%2fpasswd'),
      get('/' + 'a'.repeat(5000)),
      get('/nothing-here'),
      get('/', 'X-Long: ' + 'x'.repeat(100000) + '\r\n'),
      get('/', 'Bad Header\r\n'),
      raw('FOO / HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n'),
      raw('DELETE /index.html HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n'),
      raw('POST / HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\nConnection: close\r\n\r\nhello'),
      raw('GET / HTTP/9.9\r\n\r\n'),
      raw('\x00\x01\x02garbage\r\n\r\n'),
      raw('GET http://[::1/ HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n'),
      raw('CONNECT localhost:22 HTTP/1.1\r\nHost: localhost:22\r\n\r\n'),
      raw('GET / HTTP/1.1\r\nHost: x\r\nConnection: Upgrade\r\nUpgrade: websocket\r\n\r\n'),
    ];
    for (const status of await Promise.all(cases)) expect(typeof status === 'number' && status >= 400).toBe(true);
    expect(await get('/index.html')).toBe(200);
  });

  test('serves only under its root: a link leading out of it is refused, one inside is followed', async () => {
    const outside = fs.mkdtempSync(path.join(os.tmpdir(), 'rotorlab-outside-'));
    fs.writeFileSync(path.join(outside, 'secret.txt'), 'secret');
    fs.symlinkSync(path.join(outside, 'secret.txt'), path.join(root, 'secret.txt'));
    fs.symlinkSync(outside, path.join(root, 'out'));
    fs.symlinkSync(path.join(root, 'index.html'), path.join(root, 'inside.html'));
    try {
      expect(await get('/secret.txt')).toBe(403);
      expect(await get('/out/secret.txt')).toBe(403);
      expect(await get('/inside.html')).toBe(200);
    } finally {
      fs.rmSync(outside, { recursive: true, force: true });
    }
  });

  test('listens on loopback only', async () => {
    expect(server.address().address).toBe('127.0.0.1');
    await expect(startServer({ root, port: 0, host: '0.0.0.0' })).rejects.toThrow('loopback');
  });
});
