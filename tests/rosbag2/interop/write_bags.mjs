// write_bags.mjs OUTDIR: writes ROS 2 bags (rosbag2) for the interop tests of Kestrel's C++
// rosbag2 reader, and OUTDIR/expected.json with every message written.
//
//   KESTREL_NPM_DIR=NPM_DIR node write_bags.mjs OUTDIR      (NPM_DIR as given to setup.sh)
//
// Why: the C++ reader must read bags it did not write itself. This writer shares no code with it:
// the MCAP container comes from @mcap/core, the CDR bytes from @foxglove/rosmsg2-serialization
// (strings through a workaround, see cdrSerializer), the .db3 from sql.js (SQLite compiled to
// wasm), zstd from @foxglove/wasm-zstd and the LZ4 frames from lz4js. The C++ test reads each bag
// and compares every field with expected.json, bit for bit. verify_bags.mjs checks this output.
//
// Output (the same 3173 messages, in the same order, in every bag):
//   mcap_zstd/   rosbag2 folder: metadata.yaml + mcap_zstd_0.mcap, zstd chunks, full summary
//   mcap_lz4/    the same with LZ4-frame chunks
//   mcap_none/   the same with uncompressed chunks
//   mcap_flat.mcap  one file, no folder: no chunks, no summary section, no indexes (messages
//                straight in the data section; the footer's summary_start and
//                summary_offset_start are 0). Written "by another tool": channel ids from 0 and
//                schema dependencies named "MSG: pkg/msg/Name" instead of rosbag2's "MSG: pkg/Name".
//   sqlite/      rosbag2 folder: metadata.yaml + sqlite_0.db3 in the schema of Humble's sqlite3
//                plugin (schema version 3: tables schema, metadata, topics, messages)
//   expected.json  {"topics": [{"name", "type", "messages": [{"log_time": "<ns>", "msg": {...}}]}]}
//
// The bags look like a Humble `ros2 bag record`: MCAP profile "ros2", schema encoding "ros2msg"
// with rosbag2's complete definition text (msg_definitions.mjs), message encoding "cdr", channel
// metadata offered_qos_profiles, channel ids from 1, message sequence = 1-based count per topic,
// publish_time = log_time; metadata.yaml version 5. Messages are written in nondecreasing
// log_time (receive time) order; log_time is the header stamp plus a delay, so /fix and /pose_cov
// (delays up to 0.2 s) have header stamps out of order with the other topics.
//
// Values: a seeded PRNG (xoshiro128**) makes the bytes the same on every run. Doubles span 1e-300
// to 1e300 with both signs, plus 0, subnormals and -DBL_MAX; JSON has them in JavaScript's
// shortest round-trip form (between 2^53 and 1e21 that is integer digits: parse every field as a
// double). float32 fields hold Math.fround() values (exact as doubles; cast the parsed double to
// float to compare). No NaN or Inf
// (JSON cannot hold them). Quaternions are unit; covariances follow ROS conventions (element 0 =
// -1: not given; all zeros: unknown; otherwise diagonal or full). frame_id lengths run through
// 0..17 (CDR alignment after strings); /mode has empty, long, escaped and non-ASCII strings.

import { mkdirSync, rmSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { completeDefinition } from "./msg_definitions.mjs";
import { loadModules } from "./npm_modules.mjs";

const SEED = 0x4b455354;
const CHUNK_SIZE = 64 * 1024;
const RECORDING_START_NS = 1_799_999_992_345_678_901n; // crosses sec = 1.8e9 during the recording
const RECORDING_LENGTH_NS = 15_000_000_000n;
const LIBRARY = "kestrel tests/rosbag2/interop/write_bags.mjs";

// Offered QoS as rosbag2 (Humble) records it from the publishers: history UNKNOWN (3), depth 0,
// durations "infinite". reliability 1 = reliable, 2 = best effort; durability 1 = transient local,
// 2 = volatile.
function qosProfiles(reliability, durability) {
  const infinite = "\n    sec: 9223372036\n    nsec: 854775807";
  return (
    `- history: 3\n  depth: 0\n  reliability: ${reliability}\n  durability: ${durability}\n` +
    `  deadline:${infinite}\n  lifespan:${infinite}\n  liveliness: 1\n` +
    `  liveliness_lease_duration:${infinite}\n  avoid_ros_namespace_conventions: false`
  );
}
const RELIABLE = qosProfiles(1, 2);
const BEST_EFFORT = qosProfiles(2, 2);
const LATCHED = qosProfiles(1, 1);

// One name of each length 0..17.
const FRAME_IDS = [
  "", "w", "gp", "map", "odom", "world", "camera", "antenna", "base_lnk", "base_link",
  "sonar_left", "sonar_front", "gnss_antenna", "baro_sensor_1", "base_footprint",
  "odom_child_link", "imu_link_forward", "gps_antenna_front",
];
const MODES = [
  "HOVER", "", "TAKEOFF", "Grüße, ünïcödé — 日本語モード 🚁✈",
  'tab\tnewline\n"quote" \\backslash /slash', "LAND", "x".repeat(300), "Ω",
];
// Exact doubles and floats that readers get wrong: zero, the extremes, subnormals.
const SPECIAL_DOUBLES = [
  0, 1e-300, -1e-300, 1e300, -1e300, 5e-324, -Number.MAX_VALUE, 2.2250738585072014e-308, 1, -1,
  0.1, -123456.789,
];
const SPECIAL_FLOATS = [
  0, 1.401298464324817e-45, 1.1754943508222875e-38, 3.4028234663852886e38,
  -3.4028234663852886e38, Math.fround(0.1), -1, 1,
];

/** xoshiro128** seeded through splitmix32, with the value generators the messages use. */
class Values {
  #s;
  #view = new DataView(new ArrayBuffer(8));

  constructor(seed) {
    let x = seed >>> 0;
    const splitmix32 = () => {
      x = (x + 0x9e3779b9) >>> 0;
      let z = x;
      z = Math.imul(z ^ (z >>> 16), 0x85ebca6b);
      z = Math.imul(z ^ (z >>> 13), 0xc2b2ae35);
      return (z ^ (z >>> 16)) >>> 0;
    };
    this.#s = [splitmix32(), splitmix32(), splitmix32(), splitmix32()];
  }

  u32() {
    const s = this.#s;
    const rotl = (v, k) => (v << k) | (v >>> (32 - k));
    const result = Math.imul(rotl(Math.imul(s[1], 5), 7), 9) >>> 0;
    const t = s[1] << 9;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 11);
    return result;
  }

  /** Uniform in [0, 1) with 53 random bits. */
  unit() {
    return ((this.u32() >>> 5) * 67108864 + (this.u32() >>> 6)) / 9007199254740992;
  }

  uniform(lo, hi) {
    return lo + (hi - lo) * this.unit();
  }

  int(lo, hi) {
    return lo + Math.floor(this.unit() * (hi - lo + 1));
  }

  pick(values) {
    return values[this.int(0, values.length - 1)];
  }

  /** A random double of any magnitude from about 1e-300 to 1e300, either sign. */
  wideDouble() {
    const sign = this.u32() & 1;
    const exponent = this.int(27, 2020); // 2^-996 .. 2^997
    this.#view.setUint32(0, (sign << 31) | (exponent << 20) | (this.u32() & 0xfffff));
    this.#view.setUint32(4, this.u32());
    return this.#view.getFloat64(0);
  }

  /** A random normal float32 of any magnitude, either sign. */
  wideFloat() {
    const sign = this.u32() & 1;
    const exponent = this.int(1, 254);
    this.#view.setUint32(0, (sign << 31) | (exponent << 23) | (this.u32() & 0x7fffff));
    return this.#view.getFloat32(0);
  }

  /** Mostly a plausible value in [-scale, scale], sometimes any magnitude or a special value. */
  double(scale) {
    const r = this.unit();
    if (r < 0.05) return this.pick(SPECIAL_DOUBLES);
    if (r < 0.3) return this.wideDouble();
    return this.uniform(-scale, scale);
  }

  float(scale) {
    const r = this.unit();
    if (r < 0.05) return this.pick(SPECIAL_FLOATS);
    if (r < 0.3) return this.wideFloat();
    return Math.fround(this.uniform(-scale, scale));
  }

  vector3(scale) {
    return { x: this.double(scale), y: this.double(scale), z: this.double(scale) };
  }

  quaternion() {
    if (this.unit() < 0.05) return { x: 0, y: 0, z: 0, w: 1 };
    const q = [this.uniform(-1, 1), this.uniform(-1, 1), this.uniform(-1, 1), this.uniform(-1, 1)];
    const norm = Math.hypot(...q);
    return { x: q[0] / norm, y: q[1] / norm, z: q[2] / norm, w: q[3] / norm };
  }

  pose(scale) {
    return { position: this.vector3(scale), orientation: this.quaternion() };
  }

  /** An n x n row-major covariance: not given (-1), unknown (zeros), diagonal or full. */
  covariance(n, scale) {
    const c = new Array(n * n).fill(0);
    const mode = this.pick(["not_given", "unknown", "diagonal", "full"]);
    if (mode === "not_given") c[0] = -1;
    if (mode === "diagonal") for (let i = 0; i < n; i++) c[i * n + i] = Math.abs(this.double(scale));
    if (mode === "full") for (let i = 0; i < n * n; i++) c[i] = this.double(scale);
    return c;
  }
}

function stampOf(ns) {
  return { sec: Number(ns / 1_000_000_000n), nanosec: Number(ns % 1_000_000_000n) };
}

const ns = (seconds) => BigInt(Math.round(seconds * 1e9));

// The topics, in the order of expected.json. `delay` is the receive delay [s] added to the
// header stamp; `make(v, k, header)` builds message k. Topics without a header are stamped with
// their receive time only.
const TOPICS = [
  {
    name: "/imu", type: "sensor_msgs/msg/Imu", count: 3000, qos: BEST_EFFORT, delay: [0.0002, 0.002],
    frameId: () => "imu",
    make: (v, k, header) => ({
      header,
      orientation: v.quaternion(),
      orientation_covariance: v.covariance(3, 1e-3),
      angular_velocity: v.vector3(5),
      angular_velocity_covariance: v.covariance(3, 1e-4),
      linear_acceleration: v.vector3(20),
      linear_acceleration_covariance: v.covariance(3, 1e-2),
    }),
  },
  {
    name: "/odom", type: "nav_msgs/msg/Odometry", count: 20, qos: RELIABLE, delay: [0.001, 0.02],
    make: (v, k, header) => ({
      header,
      child_frame_id: FRAME_IDS[(k * 5 + 11) % FRAME_IDS.length],
      pose: { pose: v.pose(100), covariance: v.covariance(6, 0.1) },
      twist: {
        twist: { linear: v.vector3(10), angular: v.vector3(3) },
        covariance: v.covariance(6, 0.01),
      },
    }),
  },
  {
    name: "/pose", type: "geometry_msgs/msg/PoseStamped", count: 15, qos: RELIABLE, delay: [0.001, 0.02],
    make: (v, k, header) => ({ header, pose: v.pose(100) }),
  },
  {
    name: "/pose_cov", type: "geometry_msgs/msg/PoseWithCovarianceStamped", count: 12, qos: RELIABLE,
    delay: [0.05, 0.2],
    make: (v, k, header) => ({ header, pose: { pose: v.pose(100), covariance: v.covariance(6, 0.1) } }),
  },
  {
    name: "/point", type: "geometry_msgs/msg/PointStamped", count: 10, qos: RELIABLE, delay: [0.001, 0.02],
    make: (v, k, header) => ({ header, point: v.vector3(100) }),
  },
  {
    name: "/twist", type: "geometry_msgs/msg/TwistStamped", count: 18, qos: RELIABLE, delay: [0.001, 0.02],
    make: (v, k, header) => ({ header, twist: { linear: v.vector3(10), angular: v.vector3(3) } }),
  },
  {
    name: "/fix", type: "sensor_msgs/msg/NavSatFix", count: 15, qos: RELIABLE, delay: [0.15, 0.2],
    make: (v, k, header) => {
      const covarianceType = k % 4; // UNKNOWN, APPROXIMATED, DIAGONAL_KNOWN, KNOWN
      let covariance = new Array(9).fill(0);
      if (covarianceType === 1 || covarianceType === 2) {
        covariance = [v.uniform(0, 25), 0, 0, 0, v.uniform(0, 25), 0, 0, 0, v.uniform(0, 100)];
      } else if (covarianceType === 3) {
        covariance = covariance.map(() => v.double(10));
      }
      return {
        header,
        status: { status: [-1, 0, 1, 2][k % 4], service: v.pick([1, 2, 4, 8, 3, 15, 0]) },
        latitude: v.uniform(-90, 90),
        longitude: v.uniform(-180, 180),
        altitude: v.uniform(-100, 5000),
        position_covariance: covariance,
        position_covariance_type: covarianceType,
      };
    },
  },
  {
    name: "/range", type: "sensor_msgs/msg/Range", count: 20, qos: BEST_EFFORT, delay: [0.001, 0.02],
    make: (v, k, header) => ({
      header,
      radiation_type: k % 2,
      field_of_view: v.float(1),
      min_range: v.float(0.5),
      max_range: v.float(50),
      range: v.float(50),
    }),
  },
  {
    name: "/pressure", type: "sensor_msgs/msg/FluidPressure", count: 10, qos: BEST_EFFORT,
    delay: [0.001, 0.02],
    make: (v, k, header) => ({
      header,
      fluid_pressure: 101325 + v.double(2000),
      variance: k % 3 === 0 ? 0 : Math.abs(v.double(10)),
    }),
  },
  {
    name: "/flag", type: "std_msgs/msg/Bool", count: 5, qos: RELIABLE,
    make: (v) => ({ data: v.int(0, 1) === 1 }),
  },
  {
    name: "/mode", type: "std_msgs/msg/String", count: MODES.length, qos: LATCHED,
    make: (v, k) => ({ data: MODES[k] }),
  },
  {
    name: "/f64", type: "std_msgs/msg/Float64", count: 20, qos: RELIABLE,
    make: (v) => ({ data: v.double(1e3) }),
  },
  {
    // published together with /f64: the same receive times (ties across topics)
    name: "/f32", type: "std_msgs/msg/Float32", count: 20, qos: RELIABLE, sameTimesAs: "/f64",
    make: (v) => ({ data: v.float(1e3) }),
  },
];

// Header stamps (strictly increasing) and receive times (strictly increasing, >= stamp) of a
// topic. /imu runs at 200 Hz with jitter, and its stamps next to a second boundary are pushed
// onto it (nanosec 999999999 before, 0 after); the other topics are spread over the recording.
function schedule(v, topic) {
  const period = Number(RECORDING_LENGTH_NS) / 1e9 / topic.count;
  const stamps = [];
  for (let k = 0; k < topic.count; k++) {
    const offset = topic.name === "/imu" ? k * period + v.uniform(-0.0004, 0.0004) : (k + v.uniform(0.1, 0.9)) * period;
    stamps.push(RECORDING_START_NS + ns(offset + 0.001));
  }
  if (topic.name === "/imu") {
    const sec = stamps.map((t) => t / 1_000_000_000n);
    for (let k = 0; k < stamps.length; k++) {
      if (k > 0 && sec[k] !== sec[k - 1]) stamps[k] = sec[k] * 1_000_000_000n;
      else if (k + 1 < stamps.length && sec[k] !== sec[k + 1]) stamps[k] = sec[k] * 1_000_000_000n + 999_999_999n;
    }
  }
  const times = [];
  for (const stamp of stamps) {
    const delay = topic.delay ? ns(v.uniform(...topic.delay)) : 0n;
    const previous = times.length ? times[times.length - 1].logTime + 1000n : 0n;
    const logTime = stamp + delay > previous ? stamp + delay : previous;
    times.push({ stamp, logTime });
  }
  return times;
}

function generateTopics(v) {
  const timesByName = new Map();
  return TOPICS.map((topic, topicIndex) => {
    const times = topic.sameTimesAs ? timesByName.get(topic.sameTimesAs) : schedule(v, topic);
    timesByName.set(topic.name, times);
    const hasHeader = topic.delay !== undefined;
    const frameId = topic.frameId ?? ((k) => FRAME_IDS[(k * 7 + topicIndex * 3) % FRAME_IDS.length]);
    const messages = times.map(({ stamp, logTime }, k) => {
      const header = hasHeader ? { stamp: stampOf(stamp), frame_id: frameId(k) } : undefined;
      return { logTime, msg: topic.make(v, k, header) };
    });
    return { ...topic, messages };
  });
}

// @foxglove/cdr 3.5.0 (under rosmsg2-serialization 3.1.0) takes a string's UTF-16 length for its
// UTF-8 byte count and so truncates non-ASCII text. A CDR string is laid out exactly like a uint8[]
// sequence of its UTF-8 bytes and the terminating NUL (uint32 count aligned to 4, then the bytes),
// so MessageWriter is given the definition with string fields as uint8[] and the strings as bytes.
function cdrSerializer(m, type) {
  const utf8 = new TextEncoder();
  const definitions = m.rosmsg.parse(completeDefinition(type), { ros2: true }).map((d) => ({
    ...d,
    definitions: d.definitions.map((field) => {
      if (field.type !== "string" || field.isConstant) return field;
      if (field.isArray) throw new Error(`${type}: string arrays are not supported`);
      return { ...field, type: "uint8", isArray: true };
    }),
  }));
  const writer = new m.ros2.MessageWriter(definitions);
  const stringsAsBytes = (value) => {
    if (typeof value === "string") return Uint8Array.from([...utf8.encode(value), 0]);
    if (Array.isArray(value) || value === null || typeof value !== "object") return value;
    return Object.fromEntries(Object.entries(value).map(([key, item]) => [key, stringsAsBytes(item)]));
  };
  return (msg) => writer.writeMessage(stringsAsBytes(msg));
}

/** All messages of all topics in recording order: by log_time, ties in topic order. */
function recordingOrder(topics) {
  const all = [];
  topics.forEach((topic, topicIndex) =>
    topic.messages.forEach((m, k) => all.push({ topicIndex, k, ...m })));
  return all.sort((a, b) => (a.logTime < b.logTime ? -1 : a.logTime > b.logTime ? 1 : a.topicIndex - b.topicIndex));
}

/** IWritable that keeps the file in memory (McapWriter reuses its buffers, so copy). */
class MemoryFile {
  #parts = [];
  #size = 0n;
  position() {
    return this.#size;
  }
  async write(buffer) {
    this.#parts.push(Buffer.from(buffer));
    this.#size += BigInt(buffer.byteLength);
  }
  bytes() {
    return Buffer.concat(this.#parts);
  }
}

async function writeMcap(m, path, topics, ordered, variant) {
  const file = new MemoryFile();
  const options = variant.chunked
    ? {
        writable: file,
        startChannelId: 1,
        chunkSize: CHUNK_SIZE,
        compressChunk: variant.compress && ((data) => ({
          compression: variant.compression,
          compressedData: variant.compress(data),
        })),
      }
    : {
        writable: file,
        useChunks: false,
        useStatistics: false,
        useSummaryOffsets: false,
        repeatSchemas: false,
        repeatChannels: false,
        useMessageIndex: false,
        useChunkIndex: false,
        useMetadataIndex: false,
        useAttachmentIndex: false,
      };
  const writer = new m.mcap.McapWriter(options);
  await writer.start({ profile: "ros2", library: LIBRARY });
  const channelIds = [];
  for (const topic of topics) {
    const schemaId = await writer.registerSchema({
      name: topic.type,
      encoding: "ros2msg",
      data: new TextEncoder().encode(completeDefinition(topic.type, variant.nameStyle)),
    });
    channelIds.push(await writer.registerChannel({
      topic: topic.name,
      messageEncoding: "cdr",
      schemaId,
      metadata: new Map([["offered_qos_profiles", topic.qos]]),
    }));
  }
  for (const { topicIndex, k, logTime, cdr } of ordered) {
    await writer.addMessage({
      channelId: channelIds[topicIndex],
      sequence: k + 1,
      logTime,
      publishTime: logTime,
      data: cdr,
    });
  }
  await writer.end();
  const bytes = file.bytes();
  writeFileSync(path, bytes);
  return { bytes: bytes.length, chunks: writer.statistics?.chunkCount ?? 0 };
}

/** The rosbag2_bagfile_information map of metadata.yaml (version 5, as Humble writes it). */
function bagInformation(storage, fileName, topics, ordered) {
  const start = ordered[0].logTime;
  const duration = ordered[ordered.length - 1].logTime - start;
  const lines = [
    "version: 5",
    `storage_identifier: ${storage}`,
    "duration:",
    `  nanoseconds: ${duration}`,
    "starting_time:",
    `  nanoseconds_since_epoch: ${start}`,
    `message_count: ${ordered.length}`,
    "topics_with_message_count:",
  ];
  for (const topic of topics) {
    lines.push(
      "  - topic_metadata:",
      `      name: ${topic.name}`,
      `      type: ${topic.type}`,
      "      serialization_format: cdr",
      `      offered_qos_profiles: ${JSON.stringify(topic.qos)}`,
      `    message_count: ${topic.messages.length}`,
    );
  }
  lines.push(
    'compression_format: ""',
    'compression_mode: ""',
    "relative_file_paths:",
    `  - ${fileName}`,
    "files:",
    `  - path: ${fileName}`,
    "    starting_time:",
    `      nanoseconds_since_epoch: ${start}`,
    "    duration:",
    `      nanoseconds: ${duration}`,
    `    message_count: ${ordered.length}`,
  );
  return lines;
}

function writeMetadataYaml(dir, information) {
  const text = ["rosbag2_bagfile_information:", ...information.map((l) => `  ${l}`)].join("\n") + "\n";
  writeFileSync(join(dir, "metadata.yaml"), text);
}

/** A .db3 as Humble's rosbag2_storage_default_plugins (sqlite3, schema version 3) writes it. */
function writeSqlite(m, path, topics, ordered, information) {
  const db = new m.SQL.Database();
  db.run("CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);");
  db.run("CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,metadata TEXT NOT NULL);");
  db.run("CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL);");
  db.run("CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,timestamp INTEGER NOT NULL, data BLOB NOT NULL);");
  db.run("CREATE INDEX timestamp_idx ON messages (timestamp ASC);");
  db.run("INSERT INTO schema (schema_version, ros_distro) VALUES (?, ?)", [3, "humble"]);
  topics.forEach((topic, i) =>
    db.run(
      "INSERT INTO topics (id, name, type, serialization_format, offered_qos_profiles) VALUES (?, ?, ?, ?, ?)",
      [i + 1, topic.name, topic.type, "cdr", topic.qos],
    ));
  db.run("BEGIN TRANSACTION;");
  const insert = db.prepare("INSERT INTO messages (timestamp, topic_id, data) VALUES (?, ?, ?);");
  for (const { topicIndex, logTime, cdr } of ordered) {
    insert.run([logTime, topicIndex + 1, cdr]);
  }
  insert.free();
  db.run("COMMIT;");
  db.run("INSERT INTO metadata (metadata_version, metadata) VALUES (?, ?)", [5, information.join("\n") + "\n"]);
  const bytes = db.export();
  db.close();
  writeFileSync(path, bytes);
  return { bytes: bytes.length, chunks: 0 };
}

function writeExpected(path, topics) {
  const topicTexts = topics.map((topic) => {
    const messages = topic.messages.map(({ logTime, msg }) =>
      `    ${JSON.stringify({ log_time: logTime.toString(), msg })}`);
    return `  {"name": ${JSON.stringify(topic.name)}, "type": ${JSON.stringify(topic.type)}, "messages": [\n` +
      `${messages.join(",\n")}\n  ]}`;
  });
  writeFileSync(path, `{"topics": [\n${topicTexts.join(",\n")}\n]}\n`);
}

async function main() {
  const outDir = process.argv[2];
  if (!outDir || process.argv.length !== 3) {
    console.error("usage: KESTREL_NPM_DIR=NPM_DIR node write_bags.mjs OUTDIR");
    process.exit(2);
  }
  if (FRAME_IDS.some((id, n) => id.length !== n) || SPECIAL_FLOATS.some((f) => Math.fround(f) !== f)) {
    throw new Error("FRAME_IDS or SPECIAL_FLOATS are not what they claim to be");
  }
  const began = performance.now();
  const m = await loadModules();

  const topics = generateTopics(new Values(SEED));
  for (const topic of topics) {
    const serialize = cdrSerializer(m, topic.type);
    for (const message of topic.messages) message.cdr = serialize(message.msg);
  }
  const ordered = recordingOrder(topics);

  mkdirSync(outDir, { recursive: true });
  const written = [];
  const mcapVariants = [
    { dir: "mcap_zstd", chunked: true, nameStyle: "rosbag2", compression: "zstd", compress: (d) => m.zstd.compress(d, 3) },
    { dir: "mcap_lz4", chunked: true, nameStyle: "rosbag2", compression: "lz4", compress: (d) => m.lz4js.compress(d) },
    { dir: "mcap_none", chunked: true, nameStyle: "rosbag2" },
  ];
  for (const variant of mcapVariants) {
    const dir = join(outDir, variant.dir);
    rmSync(dir, { recursive: true, force: true });
    mkdirSync(dir);
    const fileName = `${variant.dir}_0.mcap`;
    written.push({ file: join(variant.dir, fileName), ...await writeMcap(m, join(dir, fileName), topics, ordered, variant) });
    writeMetadataYaml(dir, bagInformation("mcap", fileName, topics, ordered));
  }
  written.push({
    file: "mcap_flat.mcap",
    ...await writeMcap(m, join(outDir, "mcap_flat.mcap"), topics, ordered, { chunked: false, nameStyle: "resource" }),
  });
  {
    const dir = join(outDir, "sqlite");
    rmSync(dir, { recursive: true, force: true });
    mkdirSync(dir);
    const information = bagInformation("sqlite3", "sqlite_0.db3", topics, ordered);
    written.push({ file: join("sqlite", "sqlite_0.db3"), ...writeSqlite(m, join(dir, "sqlite_0.db3"), topics, ordered, information) });
    writeMetadataYaml(dir, information);
  }
  writeExpected(join(outDir, "expected.json"), topics);

  for (const { file, bytes, chunks } of written) {
    console.log(`${file.padEnd(28)} ${String(bytes).padStart(9)} bytes  ${chunks} chunks`);
  }
  console.log(`${ordered.length} messages on ${topics.length} topics written to ${outDir} in ${((performance.now() - began) / 1000).toFixed(2)} s`);
}

await main();
