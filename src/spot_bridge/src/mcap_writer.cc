#include "mcap_writer.h"

#include <cstring>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>

#include <spot_io/file.h>

#include "mcap_format.h"
#include "msg_definitions.h"

namespace spot_bridge {

namespace {
using mcap::kMagic;
using mcap::kMagicSize;
enum Op : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05,
  kStatistics = 0x0B, kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};

void u8(std::string& s, std::uint8_t v) { s.push_back(static_cast<char>(v)); }
void u16(std::string& s, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void u64(std::string& s, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void str(std::string& s, const std::string& v) {
  u32(s, static_cast<std::uint32_t>(v.size()));
  s += v;
}
void record(std::string& out, std::uint8_t op, const std::string& body) {
  u8(out, op);
  u64(out, body.size());
  out += body;
}
std::string StringMap(const std::map<std::string, std::string>& m) {
  std::string entries;
  for (const auto& [k, v] : m) {
    str(entries, k);
    str(entries, v);
  }
  std::string s;
  u32(s, static_cast<std::uint32_t>(entries.size()));
  return s + entries;
}
}  // namespace

McapWriter::McapWriter(std::string library) : library_(std::move(library)) {}

std::uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  for (const Schema& s : schemas_) {
    if (s.name == name) return s.id;
  }
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  std::string body;
  u16(body, s.id);
  str(body, s.name);
  str(body, s.encoding);
  str(body, s.data);
  record(data_, kSchema, body);
  schemas_.push_back(s);
  return s.id;
}

std::uint16_t McapWriter::AddChannel(std::uint16_t schema_id, const std::string& topic, const std::string& enc,
                                     const std::map<std::string, std::string>& metadata) {
  Channel c{static_cast<std::uint16_t>(channels_.size()), schema_id, topic, enc, metadata};
  std::string body;
  u16(body, c.id);
  u16(body, c.schema_id);
  str(body, c.topic);
  str(body, c.encoding);
  body += StringMap(c.metadata);
  record(data_, kChannel, body);
  channels_.push_back(c);
  counts_[c.id] = 0;
  return c.id;
}

void McapWriter::AddMessage(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                            const std::uint8_t* data, std::size_t size) {
  if (channel_id >= channels_.size()) throw std::invalid_argument("McapWriter: unknown channel " + std::to_string(channel_id));
  std::string body;
  body.reserve(22 + size);
  u16(body, channel_id);
  u32(body, sequence_[channel_id]++);
  u64(body, log_time);
  u64(body, publish_time);
  body.append(reinterpret_cast<const char*>(data), size);
  record(data_, kMessage, body);
  if (message_count_ == 0 || log_time < start_) start_ = message_count_ == 0 ? log_time : std::min(start_, log_time);
  end_ = std::max(end_, log_time);
  ++message_count_;
  ++counts_[channel_id];
}

std::string McapWriter::finish() {
  std::string out(kMagic, kMagicSize);
  {
    std::string h;
    str(h, "ros2");
    str(h, library_);
    record(out, kHeader, h);
  }
  out += data_;
  {
    std::string de;
    u32(de, 0);
    record(out, kDataEnd, de);
  }
  const std::uint64_t summary_start = out.size();
  const std::uint64_t schema_start = out.size();
  for (const Schema& s : schemas_) {
    std::string body;
    u16(body, s.id);
    str(body, s.name);
    str(body, s.encoding);
    str(body, s.data);
    record(out, kSchema, body);
  }
  const std::uint64_t channel_start = out.size();
  for (const Channel& c : channels_) {
    std::string body;
    u16(body, c.id);
    u16(body, c.schema_id);
    str(body, c.topic);
    str(body, c.encoding);
    body += StringMap(c.metadata);
    record(out, kChannel, body);
  }
  const std::uint64_t stats_start = out.size();
  {
    std::string st;
    u64(st, message_count_);
    u16(st, static_cast<std::uint16_t>(schemas_.size()));
    u32(st, static_cast<std::uint32_t>(channels_.size()));
    u32(st, 0);  // attachments
    u32(st, 0);  // metadata
    u32(st, 0);  // chunks
    u64(st, start_);
    u64(st, end_);
    std::string counts;
    for (const auto& [id, n] : counts_) {
      u16(counts, id);
      u64(counts, n);
    }
    u32(st, static_cast<std::uint32_t>(counts.size()));
    st += counts;
    record(out, kStatistics, st);
  }
  const std::uint64_t offsets_start = out.size();
  auto offset = [&](std::uint8_t op, std::uint64_t start, std::uint64_t end) {
    if (end == start) return;
    std::string so;
    u8(so, op);
    u64(so, start);
    u64(so, end - start);
    record(out, kSummaryOffset, so);
  };
  offset(kSchema, schema_start, channel_start);
  offset(kChannel, channel_start, stats_start);
  offset(kStatistics, stats_start, offsets_start);
  {
    std::string f;
    u64(f, summary_start);
    u64(f, offsets_start);
    u32(f, 0);
    record(out, kFooter, f);
  }
  out.append(kMagic, kMagicSize);
  finished_ = true;
  return out;
}

void McapWriter::close(const std::string& path) { spot_io::WriteFileAtomically(path, finish()); }

std::string Ros2MsgSchema(const std::string& type) {
  std::map<std::string, std::string> defs;
  for (const MsgDefinition& d : MsgDefinitions()) defs[d.name] = d.text;
  static const std::set<std::string> primitive = {
      "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
      "uint32", "int64", "uint64", "string", "wstring"};
  // pkg/msg/Type of every non-primitive field type of `name`'s definition.
  auto deps = [&](const std::string& name) {
    const std::string pkg = name.substr(0, name.find('/'));
    std::vector<std::string> out;
    std::istringstream in(defs.at(name));
    std::string line;
    while (std::getline(in, line)) {
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      std::istringstream ls(line);
      std::string t, field;
      if (!(ls >> t >> field)) continue;
      if (field.find('=') != std::string::npos) continue;  // a constant
      t = t.substr(0, t.find('['));
      t = t.substr(0, t.find("<="));
      if (primitive.count(t)) continue;
      const auto slash = t.find('/');
      out.push_back(slash == std::string::npos ? pkg + "/msg/" + t : t.substr(0, slash) + "/msg/" + t.substr(slash + 1));
    }
    return out;
  };
  if (!defs.count(type)) throw std::invalid_argument("no message definition for " + type);
  std::string text = defs.at(type);
  std::set<std::string> seen = {type};
  std::function<void(const std::string&)> visit = [&](const std::string& name) {
    for (const std::string& d : deps(name)) {
      if (!defs.count(d)) throw std::invalid_argument(name + ": no message definition for " + d);
      if (!seen.insert(d).second) continue;
      const std::string short_name = d.substr(0, d.find('/')) + "/" + d.substr(d.rfind('/') + 1);
      if (!text.empty() && text.back() != '\n') text += '\n';
      text += std::string(80, '=') + "\nMSG: " + short_name + "\n" + defs.at(d);
      visit(d);
    }
  };
  visit(type);
  return text;
}

std::string OfferedQosYaml(bool latched, int depth) {
  // rosbag2's format (Humble): a YAML list of the publishers' QoS profiles.
  return "- history: 1\n  depth: " + std::to_string(depth) + "\n  reliability: 1\n  durability: " +
         std::string(latched ? "1" : "2") +
         "\n  deadline:\n    sec: 2147483647\n    nsec: 4294967295\n  lifespan:\n    sec: 2147483647\n"
         "    nsec: 4294967295\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 2147483647\n"
         "    nsec: 4294967295\n  avoid_ros_namespace_conventions: false";
}

}  // namespace spot_bridge
