// Reads an MCAP file the way the Foxglove app does and prints one JSON object on stdout.
//
//   node tests/foxglove/read_mcap.mjs FILE.mcap
//
// @mcap/core's indexed reader with @mcap/support's decompressors (zstd, lz4, bz2: the WebAssembly builds
// Foxglove ships), each ros2msg schema parsed with @foxglove/rosmsg {ros2: true}, every message decoded with
// @foxglove/rosmsg2-serialization. Per channel: topic, schema name, whether the schema parsed (or its error),
// message count, decode failures (and the first error), the largest count of bytes a decode left unread, and
// the first and the last message decoded. JSON has no int64, NaN or typed arrays: a bigint outside the safe
// integer range is written as the string "<digits>n", NaN and infinities as "NaN", "Infinity", "-Infinity",
// typed arrays as arrays. Exit code 0 when the file was read (whatever the decode results), 1 when not.

import { open } from "node:fs/promises";

import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import { McapIndexedReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";

function plain(value) {
  if (typeof value === "bigint") {
    return Number.isSafeInteger(Number(value)) ? Number(value) : `${value}n`;
  }
  if (typeof value === "number" && !Number.isFinite(value)) {
    return String(value);
  }
  if (ArrayBuffer.isView(value)) {
    return Array.from(value, plain);
  }
  if (Array.isArray(value)) {
    return value.map(plain);
  }
  if (value !== null && typeof value === "object") {
    return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, plain(v)]));
  }
  return value;
}

async function main(path) {
  const handle = await open(path, "r");
  try {
    const reader = await McapIndexedReader.Initialize({
      readable: new FileHandleReadable(handle),
      decompressHandlers: await loadDecompressHandlers(),
    });
    const channels = new Map();
    for (const [id, channel] of reader.channelsById) {
      const schema = reader.schemasById.get(channel.schemaId);
      const entry = {
        topic: channel.topic,
        schema_name: schema?.name ?? "",
        schema_encoding: schema?.encoding ?? "",
        message_encoding: channel.messageEncoding,
        schema_ok: false,
        schema_error: null,
        count: 0,
        decode_failures: 0,
        first_decode_error: null,
        max_unread_bytes: 0,
        first: null,
        last: null,
      };
      let decoder = null;
      try {
        if (schema === undefined || schema.encoding !== "ros2msg") {
          throw new Error(`schema encoding ${JSON.stringify(schema?.encoding)} is not ros2msg`);
        }
        const definitions = parse(new TextDecoder().decode(schema.data), { ros2: true });
        decoder = new MessageReader(definitions);
        entry.schema_ok = true;
      } catch (error) {
        entry.schema_error = String(error?.message ?? error);
      }
      channels.set(id, { entry, decoder });
    }
    for await (const message of reader.readMessages()) {
      const { entry, decoder } = channels.get(message.channelId);
      entry.count += 1;
      if (decoder === null) {
        entry.decode_failures += 1;
        continue;
      }
      try {
        const decoded = decoder.readMessage(message.data);
        entry.max_unread_bytes = Math.max(
          entry.max_unread_bytes,
          message.data.byteLength - decoder.lastReadByteLength(),
        );
        if (entry.first === null) {
          entry.first = plain(decoded);
        }
        entry.last = decoded;
      } catch (error) {
        entry.decode_failures += 1;
        entry.first_decode_error ??= String(error?.message ?? error);
      }
    }
    const out = [...channels.values()].map(({ entry }) => ({ ...entry, last: plain(entry.last) }));
    process.stdout.write(JSON.stringify({ file: path, channels: out }) + "\n");
  } finally {
    await handle.close();
  }
}

if (process.argv.length !== 3) {
  process.stderr.write("usage: node read_mcap.mjs FILE.mcap\n");
  process.exit(2);
}
main(process.argv[2]).catch((error) => {
  process.stderr.write(`read_mcap.mjs: ${error?.stack ?? error}\n`);
  process.exit(1);
});
