#pragma once
/// @file
/// A small MCAP reader (https://mcap.dev/spec, version 0), DDS-free: the records of a file as
/// McapWriter writes it (and any unchunked or uncompressed-chunk file): Header, Schemas,
/// Channels, Messages in file order; the summary section is skipped (the data section has
/// everything). Compressed chunks (lz4, zstd) are refused by name.

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace spot_bridge {

/// A file that is not a readable MCAP: what() names the file and the byte offset.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct McapFile {
  struct Schema {
    std::uint16_t id = 0;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id = 0, schema_id = 0;
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
  };
  struct Message {
    std::uint16_t channel_id = 0;
    std::uint32_t sequence = 0;
    std::uint64_t log_time = 0, publish_time = 0;
    std::vector<std::uint8_t> data;
  };
  std::string profile, library;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<Message> messages;  ///< in file order
  /// The messages on a topic, in file order (empty if there is no such channel).
  [[nodiscard]] std::vector<const Message*> OnTopic(const std::string& topic) const;
};

/// Parses a whole MCAP file's bytes. @throws McapError (bad magic, a record cut short, a
/// message on an unknown channel, a compressed chunk, no footer).
McapFile ParseMcap(const std::string& bytes, const std::string& name = "MCAP");

/// ParseMcap of a file. @throws McapError (also if the file cannot be read).
McapFile ReadMcapFile(const std::string& path);

}  // namespace spot_bridge
