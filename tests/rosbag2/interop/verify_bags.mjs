// verify_bags.mjs OUTDIR: reads back everything write_bags.mjs wrote to OUTDIR and checks it
// against OUTDIR/expected.json. Exits 1 on any difference (listing them), 0 when all agree.
//
//   KESTREL_NPM_DIR=NPM_DIR node verify_bags.mjs OUTDIR
//
// Why: expected.json is the C++ test's truth, so the bags must hold exactly it. The reads here go
// through other code paths than the writing did:
//  - every .mcap with McapStreamReader (records in file order, chunk CRCs checked), and the
//    chunked ones also with McapIndexedReader (footer, summary CRC, summary offsets, statistics,
//    chunk indexes and the message indexes it seeks with);
//  - chunks decompressed with liblz4 (@foxglove/wasm-lz4; written by lz4js) and libzstd, and,
//    where the `lz4` and `zstd` command-line tools are installed, again with those;
//  - messages decoded with MessageReader from the definition text stored in the file's schema
//    (so the schema text itself is tested), the .db3 ones from msg_definitions.mjs (Humble's
//    sqlite3 bags carry no definitions);
//  - the .db3 with sql.js queries (table layout, schema version, metadata row, topics, messages);
//  - metadata.yaml with the `yaml` package (64-bit integers kept exact).
// Numbers are compared with Object.is, so a single changed bit is a difference; float32 fields
// must hold float32 values. The CDR bytes of each message must be the same in all five bags.

import { spawnSync } from "node:child_process";
import { existsSync, readFileSync } from "node:fs";
import { join } from "node:path";
import { completeDefinition } from "./msg_definitions.mjs";
import { loadModules } from "./npm_modules.mjs";

const MCAP_FILES = [
  { file: "mcap_zstd/mcap_zstd_0.mcap", bag: "mcap_zstd", compression: "zstd", nameStyle: "rosbag2" },
  { file: "mcap_lz4/mcap_lz4_0.mcap", bag: "mcap_lz4", compression: "lz4", nameStyle: "rosbag2" },
  { file: "mcap_none/mcap_none_0.mcap", bag: "mcap_none", compression: "", nameStyle: "rosbag2" },
  { file: "mcap_flat.mcap", compression: undefined, nameStyle: "resource" }, // no chunks, no summary
];
const SQLITE_COLUMNS = {
  schema: "schema_version INTEGER 0 1|ros_distro TEXT 1 0",
  metadata: "id INTEGER 0 1|metadata_version INTEGER 1 0|metadata TEXT 1 0",
  topics: "id INTEGER 0 1|name TEXT 1 0|type TEXT 1 0|serialization_format TEXT 1 0|offered_qos_profiles TEXT 1 0",
  messages: "id INTEGER 0 1|topic_id INTEGER 1 0|timestamp INTEGER 1 0|data BLOB 1 0",
};
const MAX_LISTED = 40;

let failures = 0;
function fail(message) {
  failures++;
  if (failures <= MAX_LISTED) console.log(`DIFF: ${message}`);
}
function expectEqual(actual, expected, what) {
  if (!Object.is(actual, expected)) fail(`${what}: ${String(actual)} != expected ${String(expected)}`);
}

/** Field-by-field comparison along the parsed definition; every field must be in both. */
function compareFields(definitions, fields, actual, expected, path) {
  const dataFields = fields.filter((f) => !f.isConstant);
  const names = dataFields.map((f) => f.name);
  for (const key of Object.keys(expected ?? {})) {
    if (!names.includes(key)) fail(`${path}.${key}: in expected.json but not in the definition`);
  }
  for (const field of dataFields) {
    const where = `${path}.${field.name}`;
    const a = actual?.[field.name];
    const e = expected?.[field.name];
    if (e === undefined) {
      fail(`${where}: missing in expected.json`);
    } else if (field.isArray) {
      const aList = Array.from(a ?? []);
      if (aList.length !== e.length) {
        fail(`${where}: ${aList.length} elements != expected ${e.length}`);
      } else {
        e.forEach((item, i) => compareValue(definitions, field, aList[i], item, `${where}[${i}]`));
      }
    } else {
      compareValue(definitions, field, a, e, where);
    }
  }
}

function compareValue(definitions, field, actual, expected, where) {
  if (field.isComplex) {
    compareFields(definitions, definitions.get(field.type), actual, expected, where);
  } else if (field.type === "time") {
    expectEqual(actual?.sec, expected.sec, `${where}.sec`);
    expectEqual(actual?.nanosec, expected.nanosec, `${where}.nanosec`);
  } else {
    if (field.type === "float32" && Math.fround(expected) !== expected) {
      fail(`${where}: expected ${expected} is not a float32 value`);
    }
    expectEqual(actual, expected, where);
  }
}

/**
 * A decoder and a comparer for one ros2msg definition text. @foxglove/rosmsg 5.0.5 only matches
 * "MSG: pkg/Name" sections to the fields that use them, so "MSG: pkg/msg/Name" (mcap_flat.mcap)
 * is rewritten to that first; the text itself is compared byte for byte elsewhere.
 */
function messageType(m, definitionText) {
  const sections = definitionText.replace(/^MSG: ([^/\s]+)\/msg\/(\S+)$/gm, "MSG: $1/$2");
  const parsed = m.rosmsg.parse(sections, { ros2: true });
  const definitions = new Map(parsed.map((d) => [d.name, d.definitions]));
  const reader = new m.ros2.MessageReader(parsed);
  return {
    compare(cdr, expected, where) {
      let decoded;
      try {
        decoded = reader.readMessage(cdr);
      } catch (error) {
        fail(`${where}: cannot decode: ${error.message}`);
        return;
      }
      if (reader.lastReadHadTrailingBytes()) fail(`${where}: bytes left over after decoding`);
      compareFields(definitions, parsed[0].definitions, decoded, expected, where);
    },
  };
}

/** The first bag read sets each message's CDR bytes; every later bag must have the same. */
function checkSameBytes(reference, key, cdr, where) {
  const known = reference.get(key);
  if (known === undefined) reference.set(key, Buffer.from(cdr));
  else if (!known.equals(Buffer.from(cdr))) fail(`${where}: CDR bytes differ from the first bag's`);
}

function checkExpected(expected) {
  for (const topic of expected.topics) {
    let previous;
    topic.messages.forEach(({ log_time: logTime, msg }, k) => {
      const t = BigInt(logTime);
      const stamp = msg.header ? BigInt(msg.header.stamp.sec) * 1_000_000_000n + BigInt(msg.header.stamp.nanosec) : undefined;
      if (stamp !== undefined && t < stamp) fail(`expected.json ${topic.name}[${k}]: log_time before header stamp`);
      if (previous && (t <= previous.t || (stamp !== undefined && stamp <= previous.stamp))) {
        fail(`expected.json ${topic.name}[${k}]: log_time or stamp not increasing`);
      }
      previous = { t, stamp };
    });
  }
}

/** A command-line decompressor's output for one chunk: undefined without the tool, null on error. */
function decompressWithTool(tool, data) {
  const run = spawnSync(tool, ["-d", "-c", "-q"], { input: data, maxBuffer: 1 << 28 });
  if (run.error?.code === "ENOENT") return undefined;
  return run.status === 0 ? run.stdout : null;
}

function readMcapStream(m, bytes, decompressHandlers, where) {
  const reader = new m.mcap.McapStreamReader({ includeChunks: true, decompressHandlers, validateCrcs: true });
  reader.append(bytes);
  const records = [];
  try {
    for (let record; (record = reader.nextRecord()); ) records.push(record);
  } catch (error) {
    fail(`${where}: McapStreamReader: ${error.message}`);
  }
  if (!reader.done()) fail(`${where}: McapStreamReader did not reach the end of the file`);
  return records;
}

async function verifyMcap(m, outDir, spec, expected, reference, report, qosByTopic) {
  const where = spec.file;
  const path = join(outDir, spec.file);
  if (!existsSync(path)) {
    fail(`${where}: missing`);
    return;
  }
  const bytes = readFileSync(path);
  const decompressHandlers = {
    zstd: (data, size) => m.zstd.decompress(data, Number(size)),
    lz4: (data, size) => m.lz4Decompress(data, Number(size)),
  };
  const records = readMcapStream(m, bytes, decompressHandlers, where);
  const ofType = (type) => records.filter((r) => r.type === type);

  const header = ofType("Header")[0];
  expectEqual(header?.profile, "ros2", `${where}: header profile`);
  const chunks = ofType("Chunk");
  const footer = ofType("Footer")[0];
  const tools = new Set();
  if (spec.compression === undefined) {
    expectEqual(chunks.length, 0, `${where}: chunks`);
    for (const type of ["MessageIndex", "ChunkIndex", "Statistics", "SummaryOffset", "MetadataIndex", "AttachmentIndex"]) {
      expectEqual(ofType(type).length, 0, `${where}: ${type} records`);
    }
    expectEqual(footer?.summaryStart, 0n, `${where}: footer summary_start`);
    expectEqual(footer?.summaryOffsetStart, 0n, `${where}: footer summary_offset_start`);
  } else {
    if (chunks.length < 2) fail(`${where}: only ${chunks.length} chunks`);
    chunks.forEach((chunk, i) => {
      expectEqual(chunk.compression, spec.compression, `${where}: chunk ${i} compression`);
      const tool = { zstd: "zstd", lz4: "lz4" }[chunk.compression];
      if (!tool) return;
      let byLibrary;
      try {
        byLibrary = Buffer.from(decompressHandlers[chunk.compression](chunk.records, chunk.uncompressedSize));
      } catch (error) {
        fail(`${where}: chunk ${i}: ${error.message}`);
        return;
      }
      const byTool = decompressWithTool(tool, chunk.records);
      if (byTool === undefined) return;
      tools.add(tool);
      if (byTool === null) fail(`${where}: chunk ${i}: the ${tool} tool cannot decompress it`);
      else if (!byTool.equals(byLibrary)) fail(`${where}: chunk ${i}: the ${tool} tool decompresses it differently`);
    });
    if (ofType("MessageIndex").length < chunks.length) fail(`${where}: fewer message indexes than chunks`);
  }

  const schemas = new Map(ofType("Schema").map((s) => [s.id, s]));
  const channels = new Map(ofType("Channel").map((c) => [c.id, c]));
  const byTopic = new Map(expected.topics.map((t) => [t.name, { topic: t, got: [] }]));
  const types = new Map();
  for (const channel of channels.values()) {
    const entry = byTopic.get(channel.topic);
    if (!entry) {
      fail(`${where}: unexpected channel ${channel.topic}`);
      continue;
    }
    const schema = schemas.get(channel.schemaId);
    const text = new TextDecoder().decode(schema?.data);
    expectEqual(schema?.name, entry.topic.type, `${where}: ${channel.topic} schema name`);
    expectEqual(schema?.encoding, "ros2msg", `${where}: ${channel.topic} schema encoding`);
    expectEqual(text, completeDefinition(entry.topic.type, spec.nameStyle), `${where}: ${channel.topic} schema text`);
    expectEqual(channel.messageEncoding, "cdr", `${where}: ${channel.topic} message encoding`);
    const qos = channel.metadata.get("offered_qos_profiles");
    if (!qos) fail(`${where}: ${channel.topic} has no offered_qos_profiles`);
    if (!qosByTopic.has(channel.topic)) qosByTopic.set(channel.topic, qos);
    expectEqual(qos, qosByTopic.get(channel.topic), `${where}: ${channel.topic} offered_qos_profiles`);
    types.set(channel.id, messageType(m, text));
  }

  let previousLogTime = 0n;
  for (const message of ofType("Message")) {
    const channel = channels.get(message.channelId);
    const entry = byTopic.get(channel?.topic);
    if (!entry) {
      fail(`${where}: message on unknown channel ${message.channelId}`);
      continue;
    }
    if (message.logTime < previousLogTime) fail(`${where}: messages not in log_time order`);
    previousLogTime = message.logTime;
    entry.got.push({ ...message, data: Buffer.from(message.data) });
  }
  for (const { topic, got } of byTopic.values()) {
    expectEqual(got.length, topic.messages.length, `${where}: ${topic.name} message count`);
    const channelId = got[0]?.channelId;
    got.forEach((message, k) => {
      const wanted = topic.messages[k];
      if (!wanted) return;
      const at = `${where}: ${topic.name}[${k}]`;
      expectEqual(message.logTime.toString(), wanted.log_time, `${at} log_time`);
      expectEqual(message.publishTime, message.logTime, `${at} publish_time`);
      expectEqual(message.sequence, k + 1, `${at} sequence`);
      types.get(channelId).compare(message.data, wanted.msg, at);
      checkSameBytes(reference, `${topic.name}#${k}`, message.data, at);
    });
  }

  if (spec.compression !== undefined) {
    await verifyMcapIndexed(m, bytes, decompressHandlers, where, chunks.length, byTopic);
  }
  report.push({ file: spec.file, bytes: bytes.length, chunks: chunks.length, compression: spec.compression === undefined ? "(no chunks)" : spec.compression || "(uncompressed)", tools: [...tools] });
}

async function verifyMcapIndexed(m, bytes, decompressHandlers, where, chunkCount, byTopic) {
  let reader;
  try {
    reader = await m.mcap.McapIndexedReader.Initialize({
      readable: {
        size: async () => BigInt(bytes.length),
        read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
      },
      decompressHandlers,
    });
  } catch (error) {
    fail(`${where}: McapIndexedReader: ${error.message}`);
    return;
  }
  if (reader.footer.summaryCrc === 0) fail(`${where}: no summary CRC`);
  expectEqual(reader.chunkIndexes.length, chunkCount, `${where}: chunk indexes`);
  for (const [opcode, name] of [[3, "schema"], [4, "channel"], [11, "statistics"], [8, "chunk index"]]) {
    if (!reader.summaryOffsetsByOpcode.has(opcode)) fail(`${where}: no summary offset for the ${name} group`);
  }
  const stats = reader.statistics;
  const total = [...byTopic.values()].reduce((n, { topic }) => n + topic.messages.length, 0);
  const logTimes = [...byTopic.values()].flatMap(({ topic }) => topic.messages.map((msg) => BigInt(msg.log_time)));
  expectEqual(stats?.messageCount, BigInt(total), `${where}: statistics message count`);
  expectEqual(stats?.chunkCount, chunkCount, `${where}: statistics chunk count`);
  expectEqual(stats?.messageStartTime, logTimes.reduce((a, b) => (a < b ? a : b)), `${where}: statistics start`);
  expectEqual(stats?.messageEndTime, logTimes.reduce((a, b) => (a > b ? a : b)), `${where}: statistics end`);
  for (const [channelId, channel] of reader.channelsById) {
    const entry = byTopic.get(channel.topic);
    expectEqual(stats?.channelMessageCounts.get(channelId), BigInt(entry.topic.messages.length), `${where}: statistics count of ${channel.topic}`);
    // One topic at a time, so that the reader has to use the message indexes of that channel.
    let k = 0;
    for await (const message of reader.readMessages({ topics: [channel.topic] })) {
      const streamed = entry.got[k];
      if (!streamed || streamed.logTime !== message.logTime || !streamed.data.equals(Buffer.from(message.data))) {
        fail(`${where}: indexed read of ${channel.topic}[${k}] differs from the stream read`);
      }
      k++;
    }
    expectEqual(k, entry.topic.messages.length, `${where}: indexed read count of ${channel.topic}`);
  }
}

function verifySqlite(m, outDir, expected, reference, report, qosByTopic) {
  const where = "sqlite/sqlite_0.db3";
  const path = join(outDir, where);
  if (!existsSync(path)) {
    fail(`${where}: missing`);
    return;
  }
  const bytes = readFileSync(path);
  const db = new m.SQL.Database(bytes);
  const rows = (sql) => {
    const result = db.exec(sql)[0];
    return result ? result.values : [];
  };
  for (const [table, columns] of Object.entries(SQLITE_COLUMNS)) {
    const got = rows(`PRAGMA table_info(${table})`).map(([, name, type, notNull, , pk]) => `${name} ${type} ${notNull} ${pk}`).join("|");
    expectEqual(got, columns, `${where}: columns of table ${table}`);
  }
  const index = rows("SELECT tbl_name, sql FROM sqlite_master WHERE type = 'index' AND name = 'timestamp_idx'");
  expectEqual(index[0]?.[0], "messages", `${where}: timestamp_idx table`);
  if (!/\(\s*timestamp\b/.test(index[0]?.[1] ?? "")) fail(`${where}: timestamp_idx is not on messages(timestamp)`);
  expectEqual(JSON.stringify(rows("SELECT schema_version, ros_distro FROM schema")), '[[3,"humble"]]', `${where}: schema row`);
  const metadataRows = rows("SELECT metadata_version, metadata FROM metadata");
  expectEqual(metadataRows.length, 1, `${where}: metadata rows`);
  expectEqual(metadataRows[0]?.[0], 5, `${where}: metadata_version`);
  const stored = m.yaml.parse(metadataRows[0]?.[1] ?? "", { intAsBigInt: true });
  const file = m.yaml.parse(readFileSync(join(outDir, "sqlite", "metadata.yaml"), "utf8"), { intAsBigInt: true });
  expectEqual(JSON.stringify(stored, bigintText), JSON.stringify(file?.rosbag2_bagfile_information, bigintText), `${where}: metadata row vs metadata.yaml`);

  const topics = rows("SELECT id, name, type, serialization_format, offered_qos_profiles FROM topics ORDER BY id");
  const topicById = new Map();
  expectEqual(topics.length, expected.topics.length, `${where}: topics`);
  for (const [id, name, type, format, qos] of topics) {
    const topic = expected.topics.find((t) => t.name === name);
    if (!topic) {
      fail(`${where}: unexpected topic ${name}`);
      continue;
    }
    expectEqual(type, topic.type, `${where}: type of ${name}`);
    expectEqual(format, "cdr", `${where}: serialization_format of ${name}`);
    expectEqual(qos, qosByTopic.get(name), `${where}: offered_qos_profiles of ${name}`);
    topicById.set(id, { topic, type: messageType(m, completeDefinition(topic.type)), k: 0 });
  }

  const statement = db.prepare("SELECT id, topic_id, timestamp, data FROM messages ORDER BY timestamp, id");
  let previous = { id: 0n, timestamp: 0n };
  while (statement.step()) {
    const [id, topicId, timestamp, data] = statement.get(null, { useBigInt: true });
    if (id <= previous.id || timestamp < previous.timestamp) fail(`${where}: messages not inserted in log_time order`);
    previous = { id, timestamp };
    const entry = topicById.get(Number(topicId));
    if (!entry) {
      fail(`${where}: message ${id} on unknown topic ${topicId}`);
      continue;
    }
    const k = entry.k++;
    const wanted = entry.topic.messages[k];
    const at = `${where}: ${entry.topic.name}[${k}]`;
    if (!wanted) {
      fail(`${at}: more messages than expected`);
      continue;
    }
    expectEqual(timestamp.toString(), wanted.log_time, `${at} timestamp`);
    if (!(data instanceof Uint8Array)) {
      fail(`${at}: data is not a BLOB`);
      continue;
    }
    entry.type.compare(data, wanted.msg, at);
    checkSameBytes(reference, `${entry.topic.name}#${k}`, data, at);
  }
  statement.free();
  for (const { topic, k } of topicById.values()) expectEqual(k, topic.messages.length, `${where}: ${topic.name} message count`);
  db.close();
  report.push({ file: where, bytes: bytes.length, chunks: 0, compression: "(sqlite3)", tools: [] });
}

const bigintText = (key, value) => (typeof value === "bigint" ? value.toString() : value);

function verifyMetadataYaml(m, outDir, bag, storage, fileName, expected, qosByTopic) {
  const where = `${bag}/metadata.yaml`;
  const path = join(outDir, bag, "metadata.yaml");
  if (!existsSync(path)) {
    fail(`${where}: missing`);
    return;
  }
  const info = m.yaml.parse(readFileSync(path, "utf8"), { intAsBigInt: true })?.rosbag2_bagfile_information ?? {};
  const logTimes = expected.topics.flatMap((t) => t.messages.map((msg) => BigInt(msg.log_time)));
  const start = logTimes.reduce((a, b) => (a < b ? a : b));
  const duration = logTimes.reduce((a, b) => (a > b ? a : b)) - start;
  expectEqual(info.version, 5n, `${where}: version`);
  expectEqual(info.storage_identifier, storage, `${where}: storage_identifier`);
  expectEqual(info.duration?.nanoseconds, duration, `${where}: duration`);
  expectEqual(info.starting_time?.nanoseconds_since_epoch, start, `${where}: starting_time`);
  expectEqual(info.message_count, BigInt(logTimes.length), `${where}: message_count`);
  expectEqual(info.compression_format, "", `${where}: compression_format`);
  expectEqual(info.compression_mode, "", `${where}: compression_mode`);
  expectEqual(JSON.stringify(info.relative_file_paths), JSON.stringify([fileName]), `${where}: relative_file_paths`);
  const files = info.files ?? [];
  expectEqual(files.length, 1, `${where}: files`);
  expectEqual(files[0]?.path, fileName, `${where}: files[0].path`);
  expectEqual(files[0]?.starting_time?.nanoseconds_since_epoch, start, `${where}: files[0].starting_time`);
  expectEqual(files[0]?.duration?.nanoseconds, duration, `${where}: files[0].duration`);
  expectEqual(files[0]?.message_count, BigInt(logTimes.length), `${where}: files[0].message_count`);
  const listed = info.topics_with_message_count ?? [];
  expectEqual(listed.length, expected.topics.length, `${where}: topics_with_message_count`);
  for (const topic of expected.topics) {
    const entry = listed.find((e) => e.topic_metadata?.name === topic.name);
    if (!entry) {
      fail(`${where}: ${topic.name} not listed`);
      continue;
    }
    expectEqual(entry.topic_metadata.type, topic.type, `${where}: ${topic.name} type`);
    expectEqual(entry.topic_metadata.serialization_format, "cdr", `${where}: ${topic.name} serialization_format`);
    expectEqual(entry.topic_metadata.offered_qos_profiles, qosByTopic.get(topic.name), `${where}: ${topic.name} offered_qos_profiles`);
    expectEqual(entry.message_count, BigInt(topic.messages.length), `${where}: ${topic.name} message_count`);
  }
}

async function main() {
  const outDir = process.argv[2];
  if (!outDir || process.argv.length !== 3) {
    console.error("usage: KESTREL_NPM_DIR=NPM_DIR node verify_bags.mjs OUTDIR");
    process.exit(2);
  }
  const began = performance.now();
  const m = await loadModules();
  const expected = JSON.parse(readFileSync(join(outDir, "expected.json"), "utf8"));
  checkExpected(expected);

  const reference = new Map(); // "topic#k" -> CDR bytes of the first bag read
  const qosByTopic = new Map(); // topic -> offered_qos_profiles of the first bag read
  const report = [];
  for (const spec of MCAP_FILES) {
    await verifyMcap(m, outDir, spec, expected, reference, report, qosByTopic);
    if (spec.bag) verifyMetadataYaml(m, outDir, spec.bag, "mcap", spec.file.split("/")[1], expected, qosByTopic);
  }
  verifySqlite(m, outDir, expected, reference, report, qosByTopic);
  verifyMetadataYaml(m, outDir, "sqlite", "sqlite3", "sqlite_0.db3", expected, qosByTopic);

  for (const { file, bytes, chunks, compression, tools } of report) {
    const toolNote = tools.length ? `, chunks also decompressed by the ${tools.join("/")} tool` : "";
    console.log(`${file.padEnd(28)} ${String(bytes).padStart(9)} bytes  ${String(chunks).padStart(3)} chunks  ${compression}${toolNote}`);
  }
  const messages = expected.topics.reduce((n, t) => n + t.messages.length, 0);
  const seconds = ((performance.now() - began) / 1000).toFixed(2);
  if (failures > 0) {
    if (failures > MAX_LISTED) console.log(`... and ${failures - MAX_LISTED} more`);
    console.log(`verify_bags: FAILED: ${failures} differences (${seconds} s)`);
    process.exit(1);
  }
  console.log(`verify_bags: OK: ${messages} messages on ${expected.topics.length} topics agree in all ${report.length} bags (${seconds} s)`);
}

await main();
