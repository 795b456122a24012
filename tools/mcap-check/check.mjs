// node check.mjs FILE: reads a recording with the MCAP project's TypeScript readers, twice: by its
// summary and indexes (McapIndexedReader, CRCs checked) and front to back (McapStreamReader, CRCs
// checked, to the closing magic). Prints one JSON line: counts per topic, the schemas, and what
// each reader saw; exits 1 with the reader's own error when either refuses the file.
import { open, readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";

const file = process.argv[2];
try {
  const decompressHandlers = await loadDecompressHandlers();
  const handle = await open(file, "r");
  const indexed = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers });
  const topics = {};
  let indexedMessages = 0;
  for await (const m of indexed.readMessages({ validateCrcs: true })) {
    const topic = indexed.channelsById.get(m.channelId).topic;
    topics[topic] = (topics[topic] ?? 0) + 1;
    indexedMessages++;
  }
  await handle.close();
  const schemas = {};
  for (const s of indexed.schemasById.values()) {
    schemas[s.name] = { encoding: s.encoding, bytes: s.data.length };
  }
  const channels = [...indexed.channelsById.values()].map((c) => ({
    topic: c.topic, messageEncoding: c.messageEncoding, schema: indexed.schemasById.get(c.schemaId)?.name,
    metadata: Object.fromEntries(c.metadata),
  }));

  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(new Uint8Array(await readFile(file)));
  let streamMessages = 0;
  let footer = false;
  for (let r; (r = stream.nextRecord()); ) {
    if (r.type === "Message") streamMessages++;
    if (r.type === "Footer") footer = true;
  }
  console.log(JSON.stringify({
    library: indexed.header.library, statisticsMessages: Number(indexed.statistics?.messageCount ?? -1),
    chunks: indexed.chunkIndexes.length, indexedMessages, streamMessages, streamDone: stream.done(), footer,
    topics, schemas, channels,
  }));
} catch (e) {
  console.error(`mcap-check: ${file}: ${e.message}`);
  process.exit(1);
}
