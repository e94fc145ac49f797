// A live Foxglove client, as Foxglove Studio / Lichtblick connect to a "Foxglove WebSocket" data
// source: @foxglove/ws-protocol's FoxgloveClient over `ws`, every advertised channel subscribed,
// each channel's schema parsed by @foxglove/rosmsg in ROS 2 mode and each message decoded by
// @foxglove/rosmsg2-serialization (the decoding the app does for schema encoding "ros2msg" +
// message encoding "cdr"). Pinned by tests/foxglove/package-lock.json.
//
//   node tests/foxglove/ws_live.mjs ws://127.0.0.1:8765 OUT.json
//
// Prints {"event": "subscribed", "topics": [...]} on stdout once every channel is subscribed and
// {"event": "first", "topic": T} when T's first message is decoded;
// on SIGTERM (or when the server closes) writes OUT.json: the server info, every channel
// (topic, schema name, encodings, the parsed definitions or the parse error) and every message
// received per topic (log time in ns as a string, receive time in ms since the client started,
// the decoded message with 64-bit integers as decimal strings), then exits 0.
import { writeFileSync } from "node:fs";
import { performance } from "node:perf_hooks";
import wsProtocol from "@foxglove/ws-protocol"; // CommonJS: no named exports under node
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;
const [url, out] = process.argv.slice(2);
// The Foxglove SDK's server (0.30) speaks the protocol under the name "foxglove.sdk.v1" and refuses
// the older name this package still exports (FoxgloveClient.SUPPORTED_SUBPROTOCOL,
// "foxglove.websocket.v1"); since 0.7.5 FoxgloveClient leaves the choice to the socket. A third
// argument offers that one name instead (the test that the old name is refused).
const subprotocol = process.argv[4] ?? "foxglove.sdk.v1";
const client = new FoxgloveClient({ ws: new WebSocket(url, [subprotocol]) });
const doc = { url, server: null, channels: {}, messages: {}, decode_errors: [], errors: [] };
const bySubscription = new Map();
let written = false;

/** JSON for decoded values as read_mcap.mjs writes them: 64-bit integers as strings, typed arrays
 * as plain lists, and the doubles JSON cannot spell (-0, NaN, ±Infinity) as {"f64": "-0" | ...}. */
function plain(_key, value) {
  if (typeof value === "bigint") return value.toString();
  if (typeof value === "number" && (Object.is(value, -0) || !Number.isFinite(value))) {
    return { f64: Object.is(value, -0) ? "-0" : String(value) };
  }
  if (ArrayBuffer.isView(value) && !(value instanceof DataView)) return Array.from(value, (v) => plain(_key, v));
  return value;
}

function finish() {
  if (written) return;
  written = true;
  writeFileSync(out, JSON.stringify(doc, plain));
  process.exit(0);
}

client.on("serverInfo", (info) => {
  doc.server = { name: info.name, capabilities: info.capabilities };
});
client.on("error", (e) => doc.errors.push(String(e?.message ?? e)));
client.on("close", finish);
client.on("advertise", (channels) => {
  for (const ch of channels) {
    const entry = { schema: ch.schemaName, schema_encoding: ch.schemaEncoding, message_encoding: ch.encoding, error: null };
    let reader = null;
    try {
      const definitions = parse(ch.schema, { ros2: true });
      entry.definitions = definitions;
      reader = new MessageReader(definitions);
    } catch (e) {
      entry.error = String(e?.message ?? e);
    }
    doc.channels[ch.topic] = entry;
    bySubscription.set(client.subscribe(ch.id), { topic: ch.topic, reader });
  }
  process.stdout.write(JSON.stringify({ event: "subscribed", topics: Object.keys(doc.channels) }) + "\n");
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const sub = bySubscription.get(subscriptionId);
  const received_ms = performance.now();
  if (!sub?.reader) return;
  try {
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    const msg = sub.reader.readMessage(bytes);
    if (!doc.messages[sub.topic]) {
      process.stdout.write(JSON.stringify({ event: "first", topic: sub.topic }) + "\n");
    }
    (doc.messages[sub.topic] ??= []).push({ log_time: timestamp.toString(), received_ms, msg });
  } catch (e) {
    doc.decode_errors.push(`${sub.topic}: ${e?.message ?? e}`);
  }
});
process.on("SIGTERM", finish);
process.on("SIGINT", finish);
