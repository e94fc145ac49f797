// Opens MCAP files with Foxglove's own readers, the code Foxglove Studio and Lichtblick run on a
// ROS 2 bag: @mcap/core's indexed reader (the file's summary, as the app opens a local file),
// @foxglove/rosmsg's parser in ROS 2 mode on each channel's ros2msg schema, and
// @foxglove/rosmsg2-serialization's MessageReader on each CDR message (what @foxglove/mcap-support's
// parseChannel does for message encoding "cdr" + schema encoding "ros2msg").
//
//   node tests/foxglove/read_mcap.mjs FILE.mcap...
//
// Prints one JSON object per file on stdout: header, metadata records, every channel (schema,
// encodings, metadata, message count, the parse error if its schema was refused) and every
// decoded message per topic (uint64/int64 as decimal strings, typed arrays as lists). Exit 0 even
// when a channel is refused: the caller (tests/foxglove/test_foxglove.py) asserts on the errors.
import { open } from "node:fs/promises";
import { McapIndexedReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

/** The readable interface @mcap/core wants, over a file handle. */
async function fileReadable(path) {
  const handle = await open(path, "r");
  const { size } = await handle.stat();
  return {
    handle,
    readable: {
      size: async () => BigInt(size),
      read: async (offset, length) => {
        const buf = new Uint8Array(Number(length));
        await handle.read(buf, 0, buf.length, Number(offset));
        return buf;
      },
    },
  };
}

/** JSON for decoded values: 64-bit integers as strings, typed arrays as plain lists, and the
 * doubles JSON cannot spell (-0, NaN, ±Infinity: JSON.stringify makes them 0 and null) as
 * {"f64": "-0" | "NaN" | "Infinity" | "-Infinity"}. */
function plain(_key, value) {
  if (typeof value === "bigint") return value.toString();
  if (typeof value === "number" && (Object.is(value, -0) || !Number.isFinite(value))) {
    return { f64: Object.is(value, -0) ? "-0" : String(value) };
  }
  if (ArrayBuffer.isView(value) && !(value instanceof DataView)) {
    return Array.from(value, (v) => plain(_key, v));
  }
  return value;
}

async function readFile(path) {
  const { handle, readable } = await fileReadable(path);
  try {
    const reader = await McapIndexedReader.Initialize({ readable });
    const channels = {};
    const decoders = new Map();
    for (const [id, ch] of reader.channelsById) {
      const schema = reader.schemasById.get(ch.schemaId);
      const entry = {
        schema: schema?.name,
        schema_encoding: schema?.encoding,
        message_encoding: ch.messageEncoding,
        metadata: Object.fromEntries(ch.metadata),
        count: 0,
        error: null,
      };
      try {
        if (ch.messageEncoding !== "cdr" || schema?.encoding !== "ros2msg") {
          throw new Error(`not a ROS 2 channel: ${ch.messageEncoding} / ${schema?.encoding}`);
        }
        const definitions = parse(new TextDecoder().decode(schema.data), { ros2: true });
        decoders.set(id, new MessageReader(definitions));
      } catch (e) {
        entry.error = String(e?.message ?? e);
      }
      channels[ch.topic] = entry;
    }
    const messages = {};
    const decodeErrors = [];
    for await (const m of reader.readMessages()) {
      const ch = reader.channelsById.get(m.channelId);
      channels[ch.topic].count += 1;
      const decoder = decoders.get(m.channelId);
      if (!decoder) continue;
      try {
        (messages[ch.topic] ??= []).push({ log_time: m.logTime.toString(), msg: decoder.readMessage(m.data) });
      } catch (e) {
        decodeErrors.push(`${ch.topic} at ${m.logTime}: ${e?.message ?? e}`);
      }
    }
    const metadata = {};
    for await (const rec of reader.readMetadata()) {
      metadata[rec.name] = Object.fromEntries(rec.metadata);
    }
    const header = { profile: reader.header.profile, library: reader.header.library };
    return { file: path, header, metadata, channels, messages, decode_errors: decodeErrors };
  } catch (e) {
    return { file: path, error: String(e?.message ?? e) };
  } finally {
    await handle.close();
  }
}

for (const path of process.argv.slice(2)) {
  process.stdout.write(JSON.stringify(await readFile(path), plain) + "\n");
}
