#include "mcap_reader.h"

#include <cstring>
#include <fstream>
#include <sstream>

#include "mcap_format.h"

namespace spot_bridge {

namespace {
using mcap::kMagic;
using mcap::kMagicSize;

// A bounded little-endian cursor over one record's body (or the file).
struct Cursor {
  const std::string& name;
  const char* p;
  std::size_t size, pos = 0, base = 0;  // base: the body's offset in the file (for messages)
  [[noreturn]] void fail(const std::string& what) const {
    throw McapError(name + ": byte " + std::to_string(base + pos) + ": " + what);
  }
  void need(std::size_t n) const {
    if (size - pos < n) fail("record cut short (" + std::to_string(n) + " bytes needed, " + std::to_string(size - pos) + " left)");
  }
  std::uint64_t uint(int bytes) {
    need(static_cast<std::size_t>(bytes));
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(p[pos + i])) << (8 * i);
    pos += static_cast<std::size_t>(bytes);
    return v;
  }
  std::string bytes(std::uint64_t n) {
    if (n > size - pos) fail("a field of " + std::to_string(n) + " bytes runs past its record");
    std::string s(p + pos, static_cast<std::size_t>(n));
    pos += static_cast<std::size_t>(n);
    return s;
  }
  std::string str() { return bytes(uint(4)); }
};

// The records of a byte range (the file's records, or a chunk's).
void ParseRecords(const std::string& name, const char* data, std::size_t size, std::size_t base, McapFile& f,
                  bool& footer) {
  Cursor c{name, data, size, 0, base};
  while (c.pos < size && !footer) {
    const auto op = static_cast<std::uint8_t>(c.uint(1));
    const std::uint64_t len = c.uint(8);
    if (len > size - c.pos) c.fail("record (opcode " + std::to_string(op) + ") of " + std::to_string(len) + " bytes runs past the end");
    Cursor r{name, data + c.pos, static_cast<std::size_t>(len), 0, base + c.pos};
    switch (op) {
      case 0x01:  // Header
        f.profile = r.str();
        f.library = r.str();
        break;
      case 0x02:  // Footer
        footer = true;
        break;
      case 0x03: {  // Schema
        McapFile::Schema s;
        s.id = static_cast<std::uint16_t>(r.uint(2));
        s.name = r.str();
        s.encoding = r.str();
        s.data = r.str();
        f.schemas.emplace(s.id, std::move(s));
        break;
      }
      case 0x04: {  // Channel
        McapFile::Channel ch;
        ch.id = static_cast<std::uint16_t>(r.uint(2));
        ch.schema_id = static_cast<std::uint16_t>(r.uint(2));
        ch.topic = r.str();
        ch.message_encoding = r.str();
        const std::uint64_t map_len = r.uint(4);
        r.need(static_cast<std::size_t>(map_len));
        const std::size_t map_end = r.pos + static_cast<std::size_t>(map_len);
        while (r.pos < map_end) {
          std::string k = r.str();
          ch.metadata[k] = r.str();
        }
        if (ch.schema_id != 0 && !f.schemas.count(ch.schema_id)) r.fail("channel " + ch.topic + " on unknown schema " + std::to_string(ch.schema_id));
        f.channels.emplace(ch.id, std::move(ch));
        break;
      }
      case 0x05: {  // Message
        McapFile::Message m;
        m.channel_id = static_cast<std::uint16_t>(r.uint(2));
        m.sequence = static_cast<std::uint32_t>(r.uint(4));
        m.log_time = r.uint(8);
        m.publish_time = r.uint(8);
        if (!f.channels.count(m.channel_id)) r.fail("message on unknown channel " + std::to_string(m.channel_id));
        m.data.assign(r.p + r.pos, r.p + r.size);
        f.messages.push_back(std::move(m));
        break;
      }
      case 0x06: {  // Chunk
        r.uint(8);
        r.uint(8);
        r.uint(8);
        r.uint(4);
        const std::string compression = r.str();
        const std::uint64_t n = r.uint(8);
        if (!compression.empty()) r.fail("a chunk compressed with " + compression + " (only uncompressed chunks are read)");
        if (n > r.size - r.pos) r.fail("chunk records run past the chunk");
        bool inner_footer = false;
        ParseRecords(name, r.p + r.pos, static_cast<std::size_t>(n), r.base + r.pos, f, inner_footer);
        break;
      }
      default:  // indexes, attachments, metadata, statistics, summary offsets, data end
        break;
    }
    c.pos += static_cast<std::size_t>(len);
  }
}
}  // namespace

std::vector<const McapFile::Message*> McapFile::OnTopic(const std::string& topic) const {
  std::vector<const Message*> out;
  for (const Message& m : messages) {
    const auto it = channels.find(m.channel_id);
    if (it != channels.end() && it->second.topic == topic) out.push_back(&m);
  }
  return out;
}

McapFile ParseMcap(const std::string& bytes, const std::string& name) {
  if (bytes.size() < 2 * kMagicSize || std::memcmp(bytes.data(), kMagic, kMagicSize) != 0) {
    throw McapError(name + ": not an MCAP file (no leading magic)");
  }
  if (std::memcmp(bytes.data() + bytes.size() - kMagicSize, kMagic, kMagicSize) != 0) {
    throw McapError(name + ": the file does not end with the MCAP magic (cut short?)");
  }
  McapFile f;
  bool footer = false;
  ParseRecords(name, bytes.data() + kMagicSize, bytes.size() - 2 * kMagicSize, kMagicSize, f, footer);
  if (!footer) throw McapError(name + ": no footer record");
  return f;
}

McapFile ReadMcapFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw McapError(path + ": cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw McapError(path + ": cannot be read");
  return ParseMcap(s.str(), path);
}

}  // namespace spot_bridge
