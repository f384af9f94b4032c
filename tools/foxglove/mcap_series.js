// What docs/images/mcap-preview.png draws, read from a run.mcap by
// @mcap/core and decoded by @foxglove/rosmsg2-serialization (the readers of
// tests/mcap_reader, found through NODE_PATH): the tensions and the position
// error of every row, the events, and the /scene markers at the times asked.
// Usage: NODE_PATH=DIR/node_modules node mcap_series.js FILE.mcap T1,T2,... (times in s)
"use strict";
const fs = require("fs");
const { McapIndexedReader } = require("@mcap/core");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");
const fzstd = require("fzstd");

async function main() {
  const bytes = new Uint8Array(fs.readFileSync(process.argv[2]));
  const wanted = (process.argv[3] ?? "").split(",").filter((t) => t !== "").map(Number);
  const reader = await McapIndexedReader.Initialize({
    readable: { size: async () => BigInt(bytes.length),
      read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)) },
    decompressHandlers: { zstd: (data, size) => fzstd.decompress(data, new Uint8Array(Number(size))) },
  });
  const readers = new Map([...reader.schemasById].map(([id, s]) =>
    [id, new MessageReader(parse(new TextDecoder().decode(s.data), { ros2: true }))]));
  const out = { t: [], t1: [], t2: [], error: [], events: [], scenes: {} };
  const topics = ["/barsim/trajectory", "/bar/error", "/barsim/events", "/scene"];
  for await (const message of reader.readMessages({ topics })) {
    const channel = reader.channelsById.get(message.channelId);
    const t = Number(message.logTime) / 1e9;
    const sceneAt = wanted.find((w) => Math.abs(w - t) < 5e-4 && out.scenes[w] === undefined);
    if (channel.topic === "/scene" && sceneAt === undefined) continue;
    const m = readers.get(channel.schemaId).readMessage(message.data);
    if (channel.topic === "/barsim/trajectory") {
      out.t.push(t);
      out.t1.push(m.t1);
      out.t2.push(m.t2);
    } else if (channel.topic === "/bar/error") {
      out.error.push([m.vector.x, m.vector.y, m.vector.z]);
    } else if (channel.topic === "/barsim/events") {
      out.events.push({ t, level: m.level, name: m.name, msg: m.msg });
    } else {
      out.scenes[sceneAt] = m.markers.map((k) => ({ ns: k.ns, id: k.id, type: k.type, pose: k.pose, scale: k.scale,
        color: k.color, points: k.points }));
    }
  }
  process.stdout.write(JSON.stringify(out));
}

main().catch((error) => {
  process.stderr.write(`mcap_series.js: ${error.stack ?? error}\n`);
  process.exit(1);
});
