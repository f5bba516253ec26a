// node readback.mjs run.mcap [--expect-topics /a,/b,...]
// Reads an MCAP file written by spot_bridge's recorder with @mcap/core (the stream reader:
// every record, the summary section and the footer checked by the library) and decodes every
// message with @foxglove/rosmsg2-serialization on the schema it names (parsed by
// @foxglove/rosmsg with ros2 semantics). Checks rosbag2's conventions: profile "ros2", schema
// encoding "ros2msg", schema names pkg/msg/Type, message encoding "cdr", ROS topic names, the
// summary's statistics matching what was read; per topic the decoded fields that must hold
// (12 joint names and positions, 4 contacts, a plan with steps, ...). Exit 0 or 1 with a message.
import { readFileSync } from "node:fs";
import { McapStreamReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

const file = process.argv[2];
const expectIdx = process.argv.indexOf("--expect-topics");
const expected = expectIdx > 0 ? process.argv[expectIdx + 1].split(",") : [];
function fail(msg) {
  console.error(`readback: ${file}: ${msg}`);
  process.exit(1);
}
if (!file) fail("usage: node readback.mjs FILE.mcap");

const reader = new McapStreamReader({ validateCrcs: true });
reader.append(new Uint8Array(readFileSync(file)));
const schemas = new Map(), channels = new Map(), decoders = new Map(), counts = new Map();
let header = null, statistics = null, footer = null, messages = 0;
const checks = {
  "sensor_msgs/msg/JointState": (m) => m.name.length === 12 && m.position.length === 12 && m.effort.length === 12,
  "sensor_msgs/msg/Imu": (m) => m.orientation_covariance[0] === -1 && Number.isFinite(m.linear_acceleration.z),
  "spot_gcs_msgs/msg/FootContacts": (m) => m.contact.length === 4 && m.name[0] === "front_left",
  "spot_gcs_msgs/msg/JointCommand": (m) => m.position.length === 12 && m.k_q_p.every((k) => k >= 0),
  "spot_gcs_msgs/msg/FootstepPlan": (m) => m.steps.length >= 2 && m.status === "optimal",
  "spot_gcs_msgs/msg/SteppingStones": (m) => m.stones.length > 0 && m.stones[0].polygon.length >= 3,
  "spot_gcs_msgs/msg/ReferenceTrajectory": (m) => m.q.length === 12 * m.t.length && m.t.length > 1,
  "nav_msgs/msg/Path": (m) => m.poses.length >= 2,
  "nav_msgs/msg/Odometry": (m) => m.child_frame_id === "body" && Number.isFinite(m.pose.pose.position.x),
  "trajectory_msgs/msg/JointTrajectory": (m) => m.joint_names.length === 12 && m.points.length > 1,
  "rosgraph_msgs/msg/Clock": (m) => m.clock.sec >= 0,
  "spot_gcs_msgs/msg/RunRecord": (m) => m.rows > 0 && m.columns[0] === "t" && m.values.length === m.rows * m.columns.length && JSON.parse(m.summary_json).status !== undefined,
};
for (let rec; (rec = reader.nextRecord()) != undefined; ) {
  switch (rec.type) {
    case "Header":
      header = rec;
      break;
    case "Schema":
      if (!schemas.has(rec.id)) schemas.set(rec.id, rec);
      break;
    case "Channel":
      if (!channels.has(rec.id)) channels.set(rec.id, rec);
      break;
    case "Message": {
      const ch = channels.get(rec.channelId);
      if (!ch) fail(`message on unknown channel ${rec.channelId}`);
      const schema = schemas.get(ch.schemaId);
      if (!decoders.has(ch.schemaId)) {
        if (schema.encoding !== "ros2msg") fail(`schema ${schema.name}: encoding ${schema.encoding}`);
        if (!/^[a-z_]+\/msg\/[A-Za-z0-9]+$/.test(schema.name)) fail(`schema name ${schema.name}`);
        const defs = parse(new TextDecoder().decode(schema.data), { ros2: true });
        decoders.set(ch.schemaId, new MessageReader(defs));
      }
      if (ch.messageEncoding !== "cdr") fail(`${ch.topic}: message encoding ${ch.messageEncoding}`);
      if (!ch.topic.startsWith("/")) fail(`topic ${ch.topic} is not a ROS name`);
      const m = decoders.get(ch.schemaId).readMessage(rec.data);
      const check = checks[schema.name];
      if (check && !check(m)) fail(`${ch.topic} (${schema.name}): unexpected content ${JSON.stringify(m).slice(0, 300)}`);
      counts.set(ch.topic, (counts.get(ch.topic) ?? 0) + 1);
      messages++;
      break;
    }
    case "Statistics":
      statistics = rec;
      break;
    case "Footer":
      footer = rec;
      break;
  }
}
if (!reader.done()) fail("the file does not end with a footer and the magic");
if (!header || header.profile !== "ros2") fail(`profile ${header?.profile}`);
if (!footer || footer.summaryStart === 0n) fail("no summary section");
if (!statistics) fail("no Statistics record in the summary");
if (statistics.messageCount !== BigInt(messages)) fail(`statistics say ${statistics.messageCount} messages, read ${messages}`);
for (const [id, n] of statistics.channelMessageCounts) {
  const topic = channels.get(id).topic;
  if (BigInt(counts.get(topic) ?? 0) !== n) fail(`${topic}: statistics ${n}, read ${counts.get(topic) ?? 0}`);
}
for (const t of expected) if (!counts.get(t)) fail(`no message on ${t}`);
for (const ch of channels.values()) {
  if (!ch.metadata.get("offered_qos_profiles")) fail(`${ch.topic}: no offered_qos_profiles metadata`);
}
console.log(`readback: ${messages} messages decoded on ${counts.size} topics: ` +
  [...counts].map(([t, n]) => `${t} ${n}`).join(", "));
