// A stand-in for `tentacle view` (the routes of docs/viewer.md): serves the built web dir and run directories
// on 127.0.0.1 with a token. For developing the front end without the C++ server, and for the benchmark's
// fallback. start(webDir, runDirs) -> {url, close()}.
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import crypto from 'node:crypto';
import { readRun, metaOf, framesOf } from './rundir.mjs';

const TYPES = { '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.css': 'text/css', '.png': 'image/png' };

export function start(webDir, runDirs) {
  const token = crypto.randomBytes(8).toString('hex');
  const runs = runDirs.map(d => { const r = readRun(d); return { meta: metaOf(r), frames: Buffer.from(framesOf(r)), dir: d }; });
  const server = http.createServer((req, res) => {
    const u = new URL(req.url, 'http://x');
    const send = (code, type, body) => { res.writeHead(code, { 'content-type': type }); res.end(body); };
    if (u.pathname.startsWith('/api/')) {
      if (u.searchParams.get('token') !== token) return send(403, 'text/plain', 'bad token');
      if (u.pathname === '/api/runs') return send(200, 'application/json', JSON.stringify(runs.map((r, id) => ({ id, name: r.meta.name, dir_name: path.basename(r.dir) }))));
      const m = /^\/api\/runs\/(\d+)\/(meta|frames)$/.exec(u.pathname);
      if (m && runs[+m[1]]) return m[2] === 'meta' ? send(200, 'application/json', JSON.stringify(runs[+m[1]].meta)) : send(200, 'application/octet-stream', runs[+m[1]].frames);
      return send(404, 'text/plain', 'not found');
    }
    const name = u.pathname === '/' ? 'index.html' : u.pathname.slice(1);
    if (name.includes('/') || name.includes('..')) return send(404, 'text/plain', 'not found');
    const file = path.join(webDir, name);
    if (!fs.existsSync(file)) return send(404, 'text/plain', 'not found');
    send(200, TYPES[path.extname(file)] || 'application/octet-stream', fs.readFileSync(file));
  });
  return new Promise(resolve => server.listen(0, '127.0.0.1', () => {
    const url = `http://127.0.0.1:${server.address().port}/?token=${token}`;
    resolve({ url, close: () => new Promise(r => server.close(r)) });
  }));
}

if (process.argv[1] && import.meta.url.endsWith(path.basename(process.argv[1]))) {
  const [webDir, ...dirs] = process.argv.slice(2);
  start(webDir, dirs).then(s => console.log(`devserver: ${s.url}`));
}
