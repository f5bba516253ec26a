// spot_bridge_stall_node (tests only): a /terrain subscriber whose Fast DDS receive thread blocks
// for good inside a callback, so that a SIGKILL finds it processing a message, not waiting for
// one: the state a node killed at a random moment is in now and then (spot_launch.cc,
// "Participant ids"). Same participant and QoS as the nodes (dds.h).
//   spot_bridge_stall_node --stall discovery|data [--domain N] [--transport shm|udp]
//                          [--participant-id I]
// discovery: the thread that reads the participant's discovery (metatraffic) port blocks in
// on_subscription_matched, called when it learns of the /terrain writer. data: the thread of the
// data (user) port blocks in on_data_available, called for the terrain sample. Prints
// "stalled in <kind>" when blocked, then waits to be killed. Exit 2 bad option, 1 internal error.
#include <unistd.h>

#include <cstdio>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <spot_gcs_msgs/msg/SteppingStonesPubSubTypes.h>

#include "node_common.h"

using namespace spot_bridge;

namespace {

class Stall : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit Stall(bool discovery) : discovery_(discovery) {}
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
    if (discovery_ && s.current_count > 0) block("discovery");
  }
  void on_data_available(eprosima::fastdds::dds::DataReader*) override {
    if (!discovery_) block("data");
  }

 private:
  [[noreturn]] static void block(const char* kind) {
    std::printf("stalled in %s\n", kind);
    std::fflush(stdout);
    for (;;) pause();
  }
  bool discovery_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"spot_bridge_stall_node: a /terrain subscriber whose receive thread blocks"};
  NodeCommon c;
  std::string stall;
  AddCommonOptions(app, c);
  app.add_option("--stall", stall, "discovery or data")->required()->check(CLI::IsMember({"discovery", "data"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    Participant p(MakeParticipantOptions(c, "stall"));
    eprosima::fastdds::dds::TypeSupport ts(new spot_gcs_msgs::msg::SteppingStonesPubSubType());
    Stall listener(stall == "discovery");
    auto* reader = p.subscriber()->create_datareader(p.topic("/terrain", ts), ReaderQos(Qos::kLatched), &listener);
    if (!reader) throw std::runtime_error("cannot create the reader of /terrain");
    for (;;) pause();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stall: %s\n", e.what());
    return 1;
  }
}
