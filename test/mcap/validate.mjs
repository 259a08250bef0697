#!/usr/bin/env node
// Validates MCAP recordings made by humanav with readers we did not write:
//   - @mcap/core McapIndexedReader (footer, summary CRC, statistics, chunk and message
//     indexes, chunk CRCs) and a McapStreamReader pass over every record,
//   - the data section CRC recomputed here,
//   - every schema parsed by @foxglove/omgidl-parser and every message decoded with
//     @foxglove/omgidl-serialization's MessageReader,
//   - optionally, decoded field values against what the test published (<file>.expect.json).
//
// Usage: node validate.mjs [--dir DIR] [--self-test] [FILE.mcap ...]
//   --dir DIR     every *.mcap in DIR, each with DIR/<name>.expect.json when present
//   --self-test   also check that this script notices a flipped bit and a wrong expectation
// Exit code 0 when every file passes, 1 otherwise.
import { createHash } from "node:crypto";
import fs from "node:fs/promises";
import os from "node:os";
import path from "node:path";
import { crc32 } from "@foxglove/crc";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";

class ValidationError extends Error {}

function check(condition, message) {
  if (!condition) throw new ValidationError(message);
}

// "header.seq", "data.length", "data.crc32", "name.0": a value of a decoded message.
function fieldValue(message, fieldPath) {
  let value = message;
  for (const part of fieldPath.split(".")) {
    if (value === undefined || value === null) return undefined;
    if (part === "length" && value.length !== undefined) value = value.length;
    else if (part === "crc32" && ArrayBuffer.isView(value))
      value = crc32(new Uint8Array(value.buffer, value.byteOffset, value.byteLength));
    else value = value[part];
  }
  return value;
}

function sameValue(actual, expected) {
  if (typeof actual === "bigint") return actual.toString() === String(expected);
  if (typeof actual === "number" && typeof expected === "number" && !Number.isInteger(expected))
    return Math.abs(actual - expected) <= 1e-9 * Math.max(1, Math.abs(expected));
  if (typeof actual === "number" && typeof expected === "string") return String(actual) === expected;
  return actual === expected;
}

// A fingerprint of message bytes (native code: JavaScript CRC-32 is slow on camera data).
function digest(bytes) {
  return createHash("md5").update(bytes).digest("hex");
}

function messageKey(channelId, sequence, logTime) {
  return `${channelId}:${sequence}:${logTime}`;
}

// Parses each schema with Foxglove's IDL parser and builds its CDR reader.
function buildDecoders(reader) {
  const decoders = new Map();
  const parsed = new Map();   // schema text -> definitions (one IDL file serves several types)
  for (const [id, channel] of reader.channelsById) {
    check(channel.messageEncoding === "cdr", `channel ${channel.topic}: message encoding ${channel.messageEncoding}`);
    const schema = reader.schemasById.get(channel.schemaId);
    check(schema, `channel ${channel.topic}: schema ${channel.schemaId} missing`);
    check(schema.encoding === "omgidl", `schema ${schema.name}: encoding ${schema.encoding}, not omgidl`);
    const text = new TextDecoder().decode(schema.data);
    let definitions = parsed.get(text);
    if (!definitions) {
      try {
        definitions = parseIDL(text);
      } catch (e) {
        throw new ValidationError(`schema ${schema.name} does not parse with @foxglove/omgidl-parser: ${e.message}`);
      }
      parsed.set(text, definitions);
    }
    check(definitions.some((d) => d.name === schema.name), `schema ${schema.name} does not define ${schema.name}`);
    decoders.set(id, { channel, schema, reader: new MessageReader(schema.name, definitions) });
  }
  return decoders;
}

async function indexedPass(file, bytes, decompressHandlers) {
  const handle = await fs.open(file, "r");
  try {
    const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers });
    const stats = reader.statistics;
    check(stats, "no Statistics record in the summary");
    check(reader.header.profile === "", `header profile '${reader.header.profile}'`);
    check(stats.schemaCount === reader.schemasById.size, `statistics say ${stats.schemaCount} schemas`);
    check(stats.channelCount === reader.channelsById.size, `statistics say ${stats.channelCount} channels`);
    check(stats.chunkCount === reader.chunkIndexes.length, `statistics say ${stats.chunkCount} chunks`);

    const decoders = buildDecoders(reader);
    const byTopic = new Map();
    const keys = new Map();   // messageKey -> digest of its bytes
    let count = 0;
    let lastLogTime = -1n;
    let minTime, maxTime;
    for await (const message of reader.readMessages({ validateCrcs: true })) {
      const decoder = decoders.get(message.channelId);
      check(decoder, `message on unknown channel ${message.channelId}`);
      check(message.logTime >= lastLogTime, `messages out of log time order at ${message.logTime}`);
      lastLogTime = message.logTime;
      minTime = minTime === undefined || message.logTime < minTime ? message.logTime : minTime;
      maxTime = maxTime === undefined || message.logTime > maxTime ? message.logTime : maxTime;
      let decoded;
      try {
        decoded = decoder.reader.readMessage(message.data);
      } catch (e) {
        throw new ValidationError(`${decoder.channel.topic} #${message.sequence}: CDR does not decode: ${e.message}`);
      }
      const topic = decoder.channel.topic;
      if (!byTopic.has(topic)) byTopic.set(topic, []);
      byTopic.get(topic).push({ decoded, sequence: message.sequence, logTime: message.logTime, publishTime: message.publishTime });
      keys.set(messageKey(message.channelId, message.sequence, message.logTime), digest(message.data));
      ++count;
    }
    check(reader.dataSectionCrc !== undefined, "DataEnd has no data section CRC");
    const dataCrc = crc32(bytes.subarray(0, Number(reader.dataEndOffset)));
    check(dataCrc === reader.dataSectionCrc, `data section CRC ${dataCrc} != stored ${reader.dataSectionCrc}`);
    check(BigInt(count) === stats.messageCount, `read ${count} messages, statistics say ${stats.messageCount}`);
    if (count > 0) {
      check(minTime === stats.messageStartTime, `first log time ${minTime} != statistics ${stats.messageStartTime}`);
      check(maxTime === stats.messageEndTime, `last log time ${maxTime} != statistics ${stats.messageEndTime}`);
    }
    for (const [id, decoder] of decoders) {
      const n = BigInt(byTopic.get(decoder.channel.topic)?.length ?? 0);
      check((stats.channelMessageCounts.get(id) ?? 0n) === n, `${decoder.channel.topic}: ${n} messages, statistics say ${stats.channelMessageCounts.get(id)}`);
    }
    return { reader, decoders, byTopic, keys, count };
  } finally {
    await handle.close();
  }
}

function streamPass(bytes, decompressHandlers, indexed) {
  // Chunk CRCs were checked by the indexed pass; this pass checks the record structure.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: false, includeChunks: true });
  const records = new Map();
  let messages = 0;
  const piece = 1 << 20;
  for (let offset = 0; offset < bytes.length; offset += piece) {
    stream.append(bytes.subarray(offset, Math.min(bytes.length, offset + piece)));
    for (let record; (record = stream.nextRecord()); ) {
      records.set(record.type, (records.get(record.type) ?? 0) + 1);
      if (record.type !== "Message") continue;
      ++messages;
      const key = messageKey(record.channelId, record.sequence, record.logTime);
      check(indexed.keys.has(key), `stream reader found message ${key} the indexed reader did not`);
      check(indexed.keys.get(key) === digest(record.data), `message ${key} differs between the two readers`);
    }
  }
  check(stream.done(), "the stream reader did not reach the footer and closing magic");
  check(messages === indexed.count, `stream reader read ${messages} messages, indexed reader ${indexed.count}`);
  check((records.get("Chunk") ?? 0) === indexed.reader.chunkIndexes.length, "chunk count differs from chunk indexes");
  check(records.get("DataEnd") === 1 && records.get("Footer") === 1, "DataEnd or Footer missing");
  return records;
}

function checkExpectations(expect, indexed) {
  if (expect.message_count !== undefined)
    check(indexed.count === expect.message_count, `${indexed.count} messages, expected ${expect.message_count}`);
  if (expect.compression !== undefined)
    for (const c of indexed.reader.chunkIndexes)
      check(c.compression === expect.compression || c.compression === "", `chunk compression '${c.compression}'`);
  for (const [topic, want] of Object.entries(expect.topics ?? {})) {
    const got = indexed.byTopic.get(topic) ?? [];
    const decoder = [...indexed.decoders.values()].find((d) => d.channel.topic === topic);
    check(decoder, `no channel for ${topic}`);
    if (want.schema !== undefined) check(decoder.schema.name === want.schema, `${topic}: schema ${decoder.schema.name}`);
    if (want.qos_profile !== undefined)
      check(decoder.channel.metadata.get("qos_profile") === want.qos_profile, `${topic}: qos_profile metadata`);
    if (want.count !== undefined) check(got.length === want.count, `${topic}: ${got.length} messages, expected ${want.count}`);
    (want.messages ?? []).forEach((fields, i) => {
      check(i < got.length, `${topic}: message ${i} missing`);
      for (const [field, value] of Object.entries(fields)) {
        const actual = fieldValue(got[i].decoded, field);
        check(sameValue(actual, value), `${topic} message ${i}: ${field} = ${actual}, expected ${value}`);
      }
    });
    (want.publish_times ?? []).forEach((t, i) =>
      check(got[i] && got[i].publishTime.toString() === String(t), `${topic} message ${i}: publish time ${got[i]?.publishTime}, expected ${t}`));
  }
}

async function validate(file, expectFile, decompressHandlers) {
  const bytes = new Uint8Array(await fs.readFile(file));
  const indexed = await indexedPass(file, bytes, decompressHandlers);
  const records = streamPass(bytes, decompressHandlers, indexed);
  let expectations = "";
  if (expectFile) {
    checkExpectations(typeof expectFile === "string" ? JSON.parse(await fs.readFile(expectFile, "utf8")) : expectFile,
                      indexed);
    expectations = ", field values as published";
  }
  const topics = [...indexed.byTopic.entries()].map(([t, m]) => `${t}=${m.length}`).join(" ");
  console.log(`ok ${path.basename(file)}: ${indexed.count} messages decoded, ${records.get("Chunk") ?? 0} chunks, ` +
              `${indexed.reader.schemasById.size} schemas parsed${expectations} [${topics}]`);
}

async function mustFail(what, run) {
  try {
    await run();
  } catch (e) {
    console.log(`ok self-test: ${what} is reported (${String(e.message).split("\n")[0]})`);
    return 0;
  }
  console.error(`FAIL self-test: ${what} went unnoticed`);
  return 1;
}

// The checks must be able to fail: a bit flipped inside a chunk and an expectation that does
// not hold are both reported.
async function selfTest(file, decompressHandlers) {
  const handle = await fs.open(file, "r");
  const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers });
  await handle.close();
  const chunk = reader.chunkIndexes[0];
  const bytes = new Uint8Array(await fs.readFile(file));
  bytes[Number(chunk.chunkStartOffset + chunk.chunkLength / 2n)] ^= 0x04;
  const damaged = path.join(await fs.mkdtemp(path.join(os.tmpdir(), "humanav-validate-")), "damaged.mcap");
  await fs.writeFile(damaged, bytes);
  let failures = await mustFail("a flipped bit in a chunk", () => validate(damaged, undefined, decompressHandlers));
  await fs.rm(path.dirname(damaged), { recursive: true });
  const wrong = { message_count: Number(reader.statistics.messageCount) + 1 };
  failures += await mustFail("a wrong message count", () => validate(file, wrong, decompressHandlers));
  return failures;
}

async function main() {
  const args = process.argv.slice(2);
  const files = [];
  let runSelfTest = false;
  for (let i = 0; i < args.length; ++i) {
    if (args[i] === "--self-test") {
      runSelfTest = true;
    } else if (args[i] === "--dir") {
      const dir = args[++i];
      for (const name of (await fs.readdir(dir)).sort())
        if (name.endsWith(".mcap")) files.push(path.join(dir, name));
    } else {
      files.push(args[i]);
    }
  }
  if (files.length === 0) {
    console.error("usage: node validate.mjs [--dir DIR] [FILE.mcap ...]: no MCAP file given or found");
    return 1;
  }
  const decompressHandlers = await loadDecompressHandlers();
  let failures = 0;
  for (const file of files) {
    const expectFile = file.replace(/\.mcap$/, ".expect.json");
    const haveExpect = await fs.access(expectFile).then(() => true, () => false);
    try {
      await validate(file, haveExpect ? expectFile : undefined, decompressHandlers);
    } catch (e) {
      ++failures;
      console.error(`FAIL ${file}: ${e instanceof ValidationError ? e.message : e.stack}`);
    }
  }
  if (runSelfTest) failures += await selfTest(files[0], decompressHandlers);
  return failures === 0 ? 0 : 1;
}

process.exitCode = await main();
