// npm start: build what is missing, then serve the page on localhost.
//   PORT=8080 npm start        (the next free port is taken if it is in use)
import { build } from './build.mjs';
import { DIST } from './paths.mjs';
import { startServer } from './server.mjs';

try {
  await build();
} catch (e) {
  console.error(`build failed: ${e.message}`);
  process.exit(1);
}
const { url } = await startServer({ root: DIST, port: Number(process.env.PORT) || 8080 });
console.log(`rotorlab browser trainer: ${url}`);
console.log('(Ctrl+C stops the server)');
