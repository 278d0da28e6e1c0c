// A static file server for the viewer, on localhost only:
//   /            tools/viewer (the page, and three.js from its node_modules)
//   /files/...   files under --files DIR (default: the directory it was started in)
//
//   node tools/viewer/serve.mjs [--port 8000] [--files DIR]
// then open http://localhost:8000/?gltf=/files/bounce.glb
import http from 'node:http';
import { createReadStream } from 'node:fs';
import { stat } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const viewerRoot = path.dirname(fileURLToPath(import.meta.url));
const types = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.json': 'application/json', '.glb': 'model/gltf-binary',
  '.gltf': 'model/gltf+json', '.png': 'image/png', '.bin': 'application/octet-stream', '.csv': 'text/csv',
};

// The file a request path names under root, or null if it would leave root.
function resolveUnder(root, requestPath) {
  const file = path.resolve(root, '.' + path.posix.normalize('/' + requestPath));
  return file === root || file.startsWith(root + path.sep) ? file : null;
}

export function startServer({ port = 8000, filesRoot = process.cwd() } = {}) {
  const files = path.resolve(filesRoot);
  const server = http.createServer(async (req, res) => {
    const url = new URL(req.url, 'http://localhost');
    let pathname;
    try {
      pathname = decodeURIComponent(url.pathname);
    } catch {
      res.writeHead(400).end('bad path');
      return;
    }
    const file = pathname.startsWith('/files/')
      ? resolveUnder(files, pathname.slice('/files'.length))
      : resolveUnder(viewerRoot, pathname === '/' ? '/index.html' : pathname);
    if (!file) {
      res.writeHead(403).end('outside the served folders');
      return;
    }
    try {
      const info = await stat(file);
      if (!info.isFile()) throw new Error('not a file');
      res.writeHead(200, { 'Content-Type': types[path.extname(file).toLowerCase()] ?? 'application/octet-stream',
                           'Content-Length': info.size, 'Cache-Control': 'no-store' });
      createReadStream(file).pipe(res);
    } catch {
      res.writeHead(404).end('not found');
    }
  });
  // Idle keep-alive connections stay open until the browser closes them: a server that times
  // them out (Node's default, 5 s) races a browser reusing one, which then sees its request
  // aborted.
  server.keepAliveTimeout = 0;
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(port, '127.0.0.1', () => resolve(server));
  });
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const args = process.argv.slice(2);
  const option = (name, fallback) => {
    const i = args.indexOf(name);
    return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
  };
  const port = Number(option('--port', '8000'));
  const filesRoot = option('--files', process.cwd());
  const server = await startServer({ port, filesRoot });
  const { port: actual } = server.address();
  console.log(`rigid viewer on http://localhost:${actual}/  (files under ${path.resolve(filesRoot)} at /files/)`);
  console.log(`  e.g. http://localhost:${actual}/?gltf=/files/bounce.glb`);
}
