// eProsima Fast DDS 2.9 (C++) on the secured pair's topics: the other DDS implementation of the
// security interop test (tests/security/test_secure_interop.py).
//
// A participant secured by an SROS2 enclave directory (PKI-DH, Access-Permissions, AES-GCM-GMAC:
// the builtin plugins, configured by the DDS Security property names) subscribes to rt/seat/state
// and, if its permissions let it create the writer, answers every state on
// rt/seat/yield_force_command with yield force FORCE (the right state_seq): with the controller's
// enclave it stands in for mr_controller_node, so the secured RustDDS plant runs a crash against
// it. Types come from tests/msgs/fastdds/seat_msgs.idl through fastddsgen.
//
// Usage: secure_peer ENCLAVE_DIR FORCE SECONDS   (ROS_DOMAIN_ID honoured)
// Prints one JSON line at exit: {"participant":..,"writer":..,"states_heard":..,"commands_sent":..}

#include "seat_msgs.h"
#include "seat_msgsPubSubTypes.h"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

using namespace eprosima::fastdds::dds;
namespace seat = seat_msgs::msg::dds_;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: secure_peer ENCLAVE_DIR FORCE SECONDS\n");
    return 2;
  }
  std::string dir = argv[1];
  double force = std::atof(argv[2]);
  double seconds = std::atof(argv[3]);
  const char* d = std::getenv("ROS_DOMAIN_ID");
  int domain = d ? std::atoi(d) : 0;

  DomainParticipantQos pq = PARTICIPANT_QOS_DEFAULT;
  pq.name("fastdds_secure_peer");
  auto& props = pq.properties().properties();
  auto file = [&](const char* f) { return "file://" + dir + "/" + f; };
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file("identity_ca.cert.pem"));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file("cert.pem"));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file("key.pem"));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file("permissions_ca.cert.pem"));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file("governance.p7s"));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file("permissions.p7s"));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");

  DomainParticipant* dp = DomainParticipantFactory::get_instance()->create_participant(domain, pq);
  if (!dp) {
    std::printf("{\"event\":\"exit\",\"participant\":\"refused\"}\n");
    return 0;
  }
  TypeSupport st(new seat::SeatState_PubSubType());
  TypeSupport ct(new seat::YieldForceCommand_PubSubType());
  st.register_type(dp);
  ct.register_type(dp);
  Topic* states_t = dp->create_topic("rt/seat/state", st.get_type_name(), TOPIC_QOS_DEFAULT);
  Topic* cmds_t = dp->create_topic("rt/seat/yield_force_command", ct.get_type_name(), TOPIC_QOS_DEFAULT);
  Subscriber* sub = dp->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  Publisher* pub = dp->create_publisher(PUBLISHER_QOS_DEFAULT);
  // seat/state is best effort, keep last (msgs/src/qos.rs SENSOR_DATA).
  DataReaderQos rq = DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
  rq.history().kind = KEEP_LAST_HISTORY_QOS;
  rq.history().depth = 100;
  DataReader* reader = (sub && states_t) ? sub->create_datareader(states_t, rq) : nullptr;
  // seat/yield_force_command: reliable, keep last (the plant's reader is best effort).
  DataWriterQos wq = DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = RELIABLE_RELIABILITY_QOS;
  wq.history().kind = KEEP_LAST_HISTORY_QOS;
  wq.history().depth = 16;
  DataWriter* writer = (pub && cmds_t) ? pub->create_datawriter(cmds_t, wq) : nullptr;

  using clk = std::chrono::steady_clock;
  auto end = clk::now() + std::chrono::duration_cast<clk::duration>(std::chrono::duration<double>(seconds));
  long heard = 0, sent = 0;
  while (clk::now() < end) {
    seat::SeatState_ s;
    SampleInfo info;
    while (reader && reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++heard;
      if (writer) {
        seat::YieldForceCommand_ c;
        c.header(s.header());
        c.state_seq(s.seq());
        c.desired_force(force);
        c.yield_force(force);
        if (writer->write(&c)) ++sent;
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  std::printf("{\"event\":\"exit\",\"participant\":\"ok\",\"reader\":\"%s\",\"writer\":\"%s\",\"states_heard\":%ld,"
              "\"commands_sent\":%ld}\n",
              reader ? "ok" : "refused", writer ? "ok" : "refused", heard, sent);
  std::fflush(stdout);
  if (reader) sub->delete_datareader(reader);
  if (writer) pub->delete_datawriter(writer);
  dp->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(dp);
  return 0;
}
