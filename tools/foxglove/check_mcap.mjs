// node tools/foxglove/check_mcap.mjs FILE.mcap: reads a bag with the readers Foxglove itself
// uses (the MCAP authors' @mcap/core with @mcap/support's zstd/lz4, Foxglove's ros2msg parser
// and CDR deserializer) and prints one JSON object: header, chunk and statistics counts, per
// topic the schema, encoding and message count, every message decoded, CRCs checked by the
// stream reader, the first PointCloud2's fields, and per DetectedObjects topic the objects and
// the first object's fields. Exit 1 with the error on any failure.
// Used by tests/mcap_export_test.cpp as an independent check of sensors/src/mcap_*.cpp.
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import fs from "node:fs";

// DetectedObjects (and ...WithFeature): the objects per topic and every field of the first
// one, as Foxglove's decoder reads them, for a field-by-field comparison.
function countObjects(t, objects, features) {
  t.objects = (t.objects ?? 0) + objects.length;
  if (t.first_object !== undefined || objects.length === 0) return;
  const o = objects[0], k = o.kinematics, p = k.pose_with_covariance.pose;
  t.first_object = {
    existence_probability: o.existence_probability,
    classification: o.classification.map((c) => [c.label, c.probability]),
    position: [p.position.x, p.position.y, p.position.z],
    orientation: [p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w],
    pose_covariance_35: k.pose_with_covariance.covariance[35],
    has_position_covariance: k.has_position_covariance,
    orientation_availability: k.orientation_availability,
    linear: [k.twist_with_covariance.twist.linear.x, k.twist_with_covariance.twist.linear.y],
    twist_covariance_0: k.twist_with_covariance.covariance[0],
    has_twist: k.has_twist,
    has_twist_covariance: k.has_twist_covariance,
    shape_type: o.shape.type,
    footprint: o.shape.footprint.points.map((q) => [q.x, q.y, q.z]),
    dimensions: [o.shape.dimensions.x, o.shape.dimensions.y, o.shape.dimensions.z],
  };
  if (features) {
    const f = features[0].feature;
    t.first_object.cluster_points = f.cluster.width * f.cluster.height;
    t.first_object.roi = [f.roi.x_offset, f.roi.y_offset, f.roi.height, f.roi.width, f.roi.do_rectify];
  }
}

async function check(file) {
  const bytes = fs.readFileSync(file);
  const decompressHandlers = await loadDecompressHandlers();
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  // The indexed reader needs the summary section, chunk indexes and message indexes.
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const decoders = new Map();
  for (const [id, s] of reader.schemasById)
    decoders.set(id, new MessageReader(parse(new TextDecoder().decode(s.data), { ros2: true })));
  const topics = {};
  for (const [id, ch] of reader.channelsById)
    topics[ch.topic] = {
      schema: reader.schemasById.get(ch.schemaId).name,
      encoding: ch.messageEncoding,
      count: 0,
      statistics_count: Number(reader.statistics?.channelMessageCounts.get(id) ?? -1),
    };
  let decoded = 0, cloudFields = null;
  for await (const msg of reader.readMessages()) {
    const ch = reader.channelsById.get(msg.channelId);
    const m = decoders.get(ch.schemaId).readMessage(msg.data);
    topics[ch.topic].count++;
    decoded++;
    if (cloudFields === null && topics[ch.topic].schema === "sensor_msgs/msg/PointCloud2")
      cloudFields = m.fields.map((f) => `${f.name}:${f.offset}:${f.datatype}`).join(" ");
    const objects = m.objects ?? m.feature_objects?.map((f) => f.object);
    if (/perception_msgs\/msg\/DetectedObjects/.test(topics[ch.topic].schema))
      countObjects(topics[ch.topic], objects, m.feature_objects);
  }
  // The stream reader walks every record and checks the data and chunk CRCs.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  let records = 0;
  while (stream.nextRecord()) records++;
  if (!stream.done()) throw new Error("stream reader did not reach the footer");
  return {
    profile: reader.header.profile,
    library: reader.header.library,
    chunks: reader.chunkIndexes.length,
    statistics_messages: Number(reader.statistics?.messageCount ?? -1),
    decoded,
    records,
    cloud_fields: cloudFields,
    topics,
  };
}

try {
  console.log(JSON.stringify(await check(process.argv[2])));
} catch (e) {
  console.error(`check_mcap: ${e.message}`);
  process.exit(1);
}
