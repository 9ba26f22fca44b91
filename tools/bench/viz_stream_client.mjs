// A page's stream without its drawing, for the latency runs of docs/benchmarks.md: what a page
// opened on another machine asks of the machine that runs the services. It connects to
// phri-viz's WebSocket (retrying until the server answers), parses every frame as the page does,
// draws nothing, and after --seconds (or on SIGTERM) prints the frames and bytes it took and its own CPU time.
// Exit 1 if it never connected.
//   node --experimental-websocket tools/bench/viz_stream_client.mjs --url ws://127.0.0.1:8080/ws --seconds 40
import { parseArgs } from 'node:util';

const { values: args } = parseArgs({
  options: { url: { type: 'string', default: 'ws://127.0.0.1:8080/ws' }, seconds: { type: 'string', default: '60' } },
});
if (typeof WebSocket === 'undefined') {
  console.error('viz stream client: no WebSocket in this node; run it with --experimental-websocket (node 20)');
  process.exit(2);
}
const end = Date.now() + 1000 * Number(args.seconds);
let frames = 0, bytes = 0, connected = false;
const types = new Map();

function connect() {
  if (Date.now() >= end) return;
  const socket = new WebSocket(args.url);
  socket.onopen = () => {
    if (!connected) console.log(`viz stream client: connected to ${args.url}`);
    connected = true;
  };
  socket.onmessage = (event) => {
    const frame = JSON.parse(event.data);
    ++frames;
    bytes += event.data.length;
    types.set(frame.type, (types.get(frame.type) ?? 0) + 1);
  };
  socket.onerror = () => {};
  socket.onclose = () => setTimeout(connect, connected ? 1000 : 300);
}
connect();

const start = Date.now();
function finish() {
  const cpu = process.cpuUsage();
  const byType = [...types].map(([t, n]) => `${t} ${n}`).join(', ');
  console.log(`viz stream client: ${frames} frames (${byType}), ${(bytes / 1e6).toFixed(2)} MB, ` +
              `${((cpu.user + cpu.system) / 1e6).toFixed(2)} CPU s in ${((Date.now() - start) / 1000).toFixed(1)} s`);
  if (!connected) console.log('viz stream client: never connected');
  process.exit(connected ? 0 : 1);
}
process.on('SIGTERM', finish);  // stopped when the run ends, as a closed page
process.on('SIGINT', finish);
setTimeout(finish, Math.max(0, end - Date.now()));
