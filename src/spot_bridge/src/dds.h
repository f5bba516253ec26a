#pragma once
/// @file
/// Fast DDS as ROS 2 speaks it (internal to spot_bridge: no stage library sees a DDS type).
/// Topics are "rt/<name>", types the fastddsgen -typeros2 names (<pkg>::msg::dds_::<T>_), data
/// little-endian CDR, participant user data "enclave=/;". QoS is set on every endpoint (Fast DDS
/// 2.9 readers default to BEST_EFFORT/VOLATILE): kStream is ROS 2's default (RELIABLE,
/// VOLATILE, KEEP_LAST 10), kLatched is spot_ros2's latched topics (RELIABLE, TRANSIENT_LOCAL,
/// KEEP_LAST 1).
///
/// Transports stay on this machine: kShm is shared memory plus UDPv4 on 127.0.0.1; kUdp is UDPv4
/// on 127.0.0.1 only. Nothing goes out of a network interface. With kShm a participant announces
/// only its shared-memory unicast locators (Fast DDS 2.9 drops the loopback UDP ones when shared
/// memory is there; checked): every unicast message between the nodes (discovery's endpoint
/// exchange, data, heartbeats, acknowledgements) goes through shared memory, UDP carries only
/// the multicast participant announcements. No UDP fallback when a shared-memory port breaks.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

namespace spot_bridge {

enum class Transport { kShm, kUdp };
/// "shm" | "udp"; throws std::invalid_argument naming the value otherwise.
Transport ParseTransport(const std::string& s);
const char* ToString(Transport t);

/// kKeepAll: RELIABLE, VOLATILE, KEEP_ALL (a writer blocks rather than drop an unacknowledged
/// sample: the loss test's command stream).
enum class Qos { kStream, kLatched, kKeepAll };

struct ParticipantOptions {
  int domain = 0;                       ///< DDS domain id, [0, 232] (ROS_DOMAIN_ID)
  Transport transport = Transport::kShm;
  std::string name = "spot_bridge";     ///< participant name (the node's)
  /// The participant id, which fixes its unicast ports (7410 + 250 domain + 2 id and the next
  /// one, UDP and shared memory alike); -1: Fast DDS takes the lowest id whose ports are free.
  /// [-1, MaxParticipantId(domain)]. Why a process restarted after a crash must not take its
  /// predecessor's id: see spot_launch.cc ("participant ids").
  int participant_id = -1;
  /// Loss tests only: UDP through Fast DDS's test transport, dropping this percentage of every
  /// outgoing RTPS packet (its per-packet knob; the per-DATA one starves repairs), [0, 100].
  int drop_percent = 0;
  /// Heartbeat period of every reliable writer, s (Fast DDS default 3 s; short for loss tests).
  double heartbeat_period = 0.1;
};

/// The largest participant id whose ports fit the domain: 119 (ROS 2's limit: the ports of id 120
/// are the next domain's), less where the ports would pass 65535 (62 on domain 232).
int MaxParticipantId(int domain);

/// One DDS participant with a publisher and a subscriber (the nodes take --domain and
/// --transport, node_common.h).
class Participant {
 public:
  /// @throws std::runtime_error if Fast DDS refuses the participant.
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  /// The topic "rt/<name without leading '/'>" with `type` registered (once per type name).
  eprosima::fastdds::dds::Topic* topic(const std::string& ros_name,
                                       eprosima::fastdds::dds::TypeSupport type);
  const ParticipantOptions& options() const { return options_; }

 private:
  ParticipantOptions options_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
};

/// "rt/" + name without its leading '/'.
std::string DdsTopicName(const std::string& ros_name);

eprosima::fastdds::dds::DataWriterQos WriterQos(Qos q, const ParticipantOptions& o);
eprosima::fastdds::dds::DataReaderQos ReaderQos(Qos q);

/// Counters of one endpoint, for the launcher's DDS statistics.
struct EndpointStats {
  std::string topic;
  std::string type;
  bool writer = true;
  std::uint64_t samples = 0;  ///< written or taken
  int matched = 0;            ///< current matches
};

/// A typed writer. PubSubType is the fastddsgen "<T>PubSubType".
template <class PubSubType>
class Writer {
 public:
  using Msg = typename PubSubType::type;
  Writer(Participant& p, const std::string& ros_topic, Qos q) : p_(p), ros_topic_(ros_topic) {
    eprosima::fastdds::dds::TypeSupport ts(new PubSubType());
    type_name_ = ts.get_type_name();
    auto* topic = p.topic(ros_topic, ts);
    writer_ = p.publisher()->create_datawriter(topic, WriterQos(q, p.options()));
    if (!writer_) throw std::runtime_error("cannot create the writer of " + ros_topic);
  }
  ~Writer() {
    if (writer_) p_.publisher()->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  bool write(Msg& m) {
    const bool ok = writer_->write(&m);
    if (ok) ++samples_;
    return ok;
  }
  int matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.current_count;
  }
  /// Waits until `n` readers matched or the timeout passed.
  bool WaitMatched(int n, std::chrono::milliseconds timeout) const;
  /// Waits until every matched reliable reader acknowledged every sample.
  bool WaitAcknowledged(std::chrono::milliseconds timeout) const {
    eprosima::fastrtps::Duration_t d(static_cast<double>(timeout.count()) / 1000.0);
    return writer_->wait_for_acknowledgments(d) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  EndpointStats stats() const { return {ros_topic_, type_name_, true, samples_, matched()}; }
  eprosima::fastdds::dds::DataWriter* get() const { return writer_; }

 private:
  Participant& p_;
  std::string ros_topic_, type_name_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::uint64_t samples_ = 0;
};

/// A typed reader, polled: take() returns the next unread sample, waiting up to a timeout.
template <class PubSubType>
class Reader {
 public:
  using Msg = typename PubSubType::type;
  Reader(Participant& p, const std::string& ros_topic, Qos q) : p_(p), ros_topic_(ros_topic) {
    eprosima::fastdds::dds::TypeSupport ts(new PubSubType());
    type_name_ = ts.get_type_name();
    auto* topic = p.topic(ros_topic, ts);
    reader_ = p.subscriber()->create_datareader(topic, ReaderQos(q));
    if (!reader_) throw std::runtime_error("cannot create the reader of " + ros_topic);
  }
  ~Reader() {
    if (reader_) p_.subscriber()->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  /// The next valid sample into m; false if none arrived within `timeout`.
  bool take(Msg& m, std::chrono::microseconds timeout = std::chrono::microseconds(0)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      eprosima::fastdds::dds::SampleInfo info;
      while (reader_->take_next_sample(&m, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) {
          ++samples_;
          return true;
        }
      }
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) return false;
      const double left = std::chrono::duration<double>(deadline - now).count();
      reader_->wait_for_unread_message(eprosima::fastrtps::Duration_t(std::min(left, 0.05)));
    }
  }
  int matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    return s.current_count;
  }
  EndpointStats stats() const { return {ros_topic_, type_name_, false, samples_, matched()}; }
  eprosima::fastdds::dds::DataReader* get() const { return reader_; }

 private:
  Participant& p_;
  std::string ros_topic_, type_name_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::uint64_t samples_ = 0;
};

template <class PubSubType>
bool Writer<PubSubType>::WaitMatched(int n, std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (matched() < n) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace spot_bridge
