// Reads a barsim run.mcap with independent readers and prints what it found
// as one JSON object (tests/integration/test_mcap.py checks it):
// @mcap/core's stream reader walks every record (CRCs validated) and its
// indexed reader reads the summary, the chunk index and the messages;
// @foxglove/rosmsg parses each schema and @foxglove/rosmsg2-serialization
// decodes every message with it; fzstd decompresses the zstd chunks; node's
// own zlib.crc32 checks the data section's CRC.
// Usage: node check_mcap.js FILE.mcap [T1,T2,...] [START:END]: also the /scene messages logged at those
// times [ns], and the /bar/pose messages of [START, END] [ns] read through the index, with the bytes read.
"use strict";
const fs = require("fs");
const zlib = require("zlib");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");
const fzstd = require("fzstd");

const decompressHandlers = { zstd: (data, size) => fzstd.decompress(data, new Uint8Array(Number(size))) };
// JSON of a decoded record or message: bigints as strings, maps as objects, byte arrays as lists.
const plain = (value) =>
  JSON.parse(JSON.stringify(value, (_, v) =>
    typeof v === "bigint" ? v.toString() : v instanceof Map ? Object.fromEntries(v) : ArrayBuffer.isView(v) ? [...v] : v));

function streamRecords(bytes) {
  const reader = new McapStreamReader({ includeChunks: true, decompressHandlers, validateCrcs: true });
  reader.append(bytes);
  const counts = {};
  let record;
  while ((record = reader.nextRecord()) !== undefined) counts[record.type] = (counts[record.type] ?? 0) + 1;
  return { done: reader.done(), records: counts };
}

async function main() {
  const bytes = new Uint8Array(fs.readFileSync(process.argv[2]));
  let bytesRead = 0;
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => {
      bytesRead += Number(length);
      return bytes.subarray(Number(offset), Number(offset + length));
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const out = {
    header: plain(reader.header),
    stream: streamRecords(bytes),
    data_section_crc: reader.dataSectionCrc,
    data_section_crc_recomputed: zlib.crc32(bytes.subarray(0, Number(reader.dataEndOffset))),
    statistics: plain(reader.statistics),
    chunks: reader.chunkIndexes.map((c) => ({ compression: c.compression, compressed: c.compressedSize.toString(),
      uncompressed: c.uncompressedSize.toString(), indexed_channels: c.messageIndexOffsets.size })),
    summary_offsets: [...reader.summaryOffsetsByOpcode.keys()],
    schemas: {},
    channels: {},
    metadata: {},
    scene_at: {},
  };
  const sceneTimes = new Set((process.argv[3] ?? "").split(",").filter((t) => t !== ""));
  const readers = new Map();
  for (const [id, schema] of reader.schemasById) {
    const text = new TextDecoder().decode(schema.data);
    out.schemas[schema.name] = { encoding: schema.encoding, types: parse(text, { ros2: true }).length };
    readers.set(id, new MessageReader(parse(text, { ros2: true })));
  }
  for (const channel of reader.channelsById.values()) {
    out.channels[channel.topic] = { schema: reader.schemasById.get(channel.schemaId).name,
      message_encoding: channel.messageEncoding, count: 0, log_times: [], first: null, last: null, decoded: [] };
  }
  let previous = -1n, ordered = true;
  for await (const message of reader.readMessages({ validateCrcs: true })) {
    const channel = reader.channelsById.get(message.channelId);
    const entry = out.channels[channel.topic];
    const decoded = readers.get(channel.schemaId).readMessage(message.data);
    if (message.logTime < previous) ordered = false;
    previous = message.logTime;
    if (message.publishTime !== message.logTime) throw new Error(`${channel.topic}: publish time != log time`);
    entry.count += 1;
    if (entry.first === null) entry.first = plain(decoded);
    entry.last = plain(decoded);
    if (channel.topic === "/bar/pose") entry.log_times.push(message.logTime.toString());
    if (channel.topic === "/scene" && sceneTimes.has(message.logTime.toString())) {
      out.scene_at[message.logTime.toString()] = plain(decoded);
    }
    if (channel.topic === "/barsim/events" || channel.topic === "/rosout" || entry.decoded.length < 3) {
      entry.decoded.push({ log_time: message.logTime.toString(), message: plain(decoded) });
    }
  }
  out.messages_in_time_order = ordered;
  if (process.argv[4]) {  // a seek: only the chunks of [start, end] are read
    const [start, end] = process.argv[4].split(":").map(BigInt);
    bytesRead = 0;
    const times = [];
    for await (const m of reader.readMessages({ topics: ["/bar/pose"], startTime: start, endTime: end })) {
      times.push(m.logTime.toString());
    }
    out.seek = { log_times: times, bytes_read: bytesRead, file_size: bytes.length };
  }
  for await (const record of reader.readMetadata()) out.metadata[record.name] = Object.fromEntries(record.metadata);
  process.stdout.write(JSON.stringify(out));
}

main().catch((error) => {
  process.stderr.write(`check_mcap.js: ${error.stack ?? error}\n`);
  process.exit(1);
});
