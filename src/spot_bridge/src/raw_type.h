#pragma once
/// @file
/// A TopicDataType that carries a sample's serialized bytes unchanged (the CDR with its
/// encapsulation header): the recorder subscribes with it under any ROS 2 type name, as
/// rosbag2 records serialized messages without deserializing them.

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace spot_bridge {

struct RawSample {
  std::vector<std::uint8_t> bytes;
};

class RawPubSubType : public eprosima::fastdds::dds::TopicDataType {
 public:
  using type = RawSample;
  explicit RawPubSubType(const std::string& type_name) {
    setName(type_name.c_str());
    m_typeSize = 4096;  // a preallocation hint; larger samples are reallocated
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    auto* s = static_cast<RawSample*>(data);
    if (payload->max_size < s->bytes.size()) payload->reserve(static_cast<std::uint32_t>(s->bytes.size()));
    std::memcpy(payload->data, s->bytes.data(), s->bytes.size());
    payload->length = static_cast<std::uint32_t>(s->bytes.size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    auto* s = static_cast<RawSample*>(data);
    s->bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data]() { return static_cast<uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

}  // namespace spot_bridge
