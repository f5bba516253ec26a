#include "dds.h"

#include <algorithm>
#include <mutex>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>

namespace spot_bridge {

using namespace eprosima::fastdds::dds;
using eprosima::fastdds::rtps::SharedMemTransportDescriptor;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
using eprosima::fastdds::rtps::test_UDPv4TransportDescriptor;

Transport ParseTransport(const std::string& s) {
  if (s == "shm") return Transport::kShm;
  if (s == "udp") return Transport::kUdp;
  throw std::invalid_argument("--transport: expected shm or udp, got '" + s + "'");
}

const char* ToString(Transport t) { return t == Transport::kShm ? "shm" : "udp"; }

std::string DdsTopicName(const std::string& ros_name) {
  return "rt/" + (ros_name.rfind('/', 0) == 0 ? ros_name.substr(1) : ros_name);
}

int MaxParticipantId(int domain) {
  // Fast DDS's (and RTPS's) well-known ports: PB 7400, DG 250, PG 2, d1 10, d3 11: the user
  // unicast port of id i is 7400 + 250 domain + 11 + 2 i.
  return std::min(119, (65535 - (7400 + 250 * domain + 11)) / 2);
}

Participant::Participant(const ParticipantOptions& o) : options_(o) {
  if (o.domain < 0 || o.domain > 232) {
    throw std::invalid_argument("--domain: expected 0..232, got " + std::to_string(o.domain));
  }
  if (o.participant_id < -1 || o.participant_id > MaxParticipantId(o.domain)) {
    throw std::invalid_argument("--participant-id: expected -1..." + std::to_string(MaxParticipantId(o.domain)) +
                                " on domain " + std::to_string(o.domain) + ", got " + std::to_string(o.participant_id));
  }
  DomainParticipantQos qos = PARTICIPANT_QOS_DEFAULT;
  qos.name(o.name);
  // ROS 2 (rmw_fastrtps) puts the security enclave into the participant's user data.
  const std::string enclave = "enclave=/;";
  qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(enclave.begin(), enclave.end()));
  if (o.participant_id >= 0) qos.wire_protocol().participant_id = o.participant_id;
  qos.transport().use_builtin_transports = false;
  if (o.drop_percent > 0) {
    auto t = std::make_shared<test_UDPv4TransportDescriptor>();
    t->interfaceWhiteList.push_back("127.0.0.1");
    t->percentageOfMessagesToDrop = static_cast<std::uint8_t>(o.drop_percent);
    qos.transport().user_transports.push_back(t);
  } else {
    if (o.transport == Transport::kShm) {
      qos.transport().user_transports.push_back(std::make_shared<SharedMemTransportDescriptor>());
    }
    auto udp = std::make_shared<UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.push_back("127.0.0.1");
    qos.transport().user_transports.push_back(udp);
  }
  participant_ = DomainParticipantFactory::get_instance()->create_participant(
      static_cast<DomainId_t>(o.domain), qos);
  if (!participant_) throw std::runtime_error("Fast DDS refused the participant (domain " + std::to_string(o.domain) + ")");
  publisher_ = participant_->create_publisher(PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("Fast DDS refused the publisher/subscriber");
}

Participant::~Participant() {
  if (participant_) {
    participant_->delete_contained_entities();
    DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

Topic* Participant::topic(const std::string& ros_name, TypeSupport type) {
  const std::string name = DdsTopicName(ros_name);
  if (TopicDescription* d = participant_->lookup_topicdescription(name)) {
    return dynamic_cast<Topic*>(d);
  }
  if (participant_->find_type(type.get_type_name()).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register type " + type.get_type_name());
    }
  }
  Topic* t = participant_->create_topic(name, type.get_type_name(), TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error("cannot create topic " + name);
  return t;
}

DataWriterQos WriterQos(Qos q, const ParticipantOptions& o) {
  DataWriterQos w = DATAWRITER_QOS_DEFAULT;
  w.reliability().kind = RELIABLE_RELIABILITY_QOS;
  w.history().kind = KEEP_LAST_HISTORY_QOS;
  if (q == Qos::kLatched) {
    w.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
    w.history().depth = 1;
  } else if (q == Qos::kKeepAll) {
    w.durability().kind = VOLATILE_DURABILITY_QOS;
    w.history().kind = KEEP_ALL_HISTORY_QOS;
    w.resource_limits().max_samples = 20000;
    w.resource_limits().max_samples_per_instance = 20000;
  } else {
    w.durability().kind = VOLATILE_DURABILITY_QOS;
    w.history().depth = 10;
  }
  w.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(o.heartbeat_period);
  // Synchronous publication (no async thread): lowest latency for the control loop.
  w.publish_mode().kind = SYNCHRONOUS_PUBLISH_MODE;
  return w;
}

DataReaderQos ReaderQos(Qos q) {
  DataReaderQos r = DATAREADER_QOS_DEFAULT;
  r.reliability().kind = RELIABLE_RELIABILITY_QOS;
  r.history().kind = KEEP_LAST_HISTORY_QOS;
  if (q == Qos::kLatched) {
    r.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
    r.history().depth = 1;
  } else if (q == Qos::kKeepAll) {
    r.durability().kind = VOLATILE_DURABILITY_QOS;
    r.history().kind = KEEP_ALL_HISTORY_QOS;
    r.resource_limits().max_samples = 20000;
    r.resource_limits().max_samples_per_instance = 20000;
  } else {
    r.durability().kind = VOLATILE_DURABILITY_QOS;
    r.history().depth = 10;
  }
  return r;
}

}  // namespace spot_bridge
