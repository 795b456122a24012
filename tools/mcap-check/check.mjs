// node check.mjs FILE: reads a recording with the MCAP project's TypeScript readers, twice: by its
// summary and indexes (McapIndexedReader, CRCs checked) and front to back (McapStreamReader, CRCs
// checked, to the closing magic), and decodes every message from its channel's omgidl schema with
// Foxglove's own parser and CDR deserializer (what Foxglove does with the file). Prints one JSON
// line: counts per topic, the schemas, what each reader saw, the messages decoded per topic and
// the last hdr.seq decoded on each; exits 1 with the reader's own error when either refuses the file.
import { open, readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

const file = process.argv[2];
try {
  const decompressHandlers = await loadDecompressHandlers();
  const handle = await open(file, "r");
  const indexed = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers });
  const decoders = new Map();
  const decodeErrors = [];
  for (const [id, s] of indexed.schemasById) {
    try {
      decoders.set(id, new MessageReader(s.name, parseIDL(new TextDecoder().decode(s.data))));
    } catch (e) {
      decodeErrors.push(`schema ${s.name}: ${e.message}`);
    }
  }
  const topics = {};
  const decoded = {};
  const lastSeq = {};
  let indexedMessages = 0;
  for await (const m of indexed.readMessages({ validateCrcs: true })) {
    const channel = indexed.channelsById.get(m.channelId);
    const topic = channel.topic;
    topics[topic] = (topics[topic] ?? 0) + 1;
    indexedMessages++;
    const decoder = decoders.get(channel.schemaId);
    if (decoder) {
      try {
        const sample = decoder.readMessage(m.data);
        decoded[topic] = (decoded[topic] ?? 0) + 1;
        lastSeq[topic] = sample.hdr?.seq;
      } catch (e) {
        if (decodeErrors.length < 10) decodeErrors.push(`${topic}: ${e.message}`);
      }
    }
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
    topics, decoded, lastSeq, decodeErrors, schemas, channels,
  }));
} catch (e) {
  console.error(`mcap-check: ${file}: ${e.message}`);
  process.exit(1);
}
