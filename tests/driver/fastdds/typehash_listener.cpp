// eProsima Fast DDS 2.9 (C++): prints the USER_DATA of every reader, writer and participant it
// discovers, as ROS 2's rmw_fastrtps reads it (tests/driver/test_type_hash.py).
//
// A DomainParticipantListener's on_publisher_discovery / on_subscriber_discovery get the remote
// endpoint's WriterProxyData / ReaderProxyData: its QoS holds m_userData, which Fast DDS fills from
// PID_USER_DATA of the SEDP sample. One line per discovered entity, tab-separated, on stdout:
//   w|r  TOPIC  TYPE  USER_DATA-as-hex
//   p    NAME   -     USER_DATA-as-hex
//
// Usage: typehash_listener SECONDS   (ROS_DOMAIN_ID honoured). Exit 0 after SECONDS.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>

using namespace eprosima::fastdds::dds;
using namespace eprosima::fastrtps::rtps;

static std::string hex(const UserDataQosPolicy& ud) {
  std::string s;
  char buf[3];
  for (auto b : ud.data_vec()) {
    std::snprintf(buf, sizeof buf, "%02x", b);
    s += buf;
  }
  return s;
}

class Listener : public DomainParticipantListener {
 public:
  void on_publisher_discovery(DomainParticipant*, WriterDiscoveryInfo&& info) override {
    if (info.status == WriterDiscoveryInfo::DISCOVERED_WRITER) {
      line("w", info.info.topicName().to_string(), info.info.typeName().to_string(), hex(info.info.m_qos.m_userData));
    }
  }
  void on_subscriber_discovery(DomainParticipant*, ReaderDiscoveryInfo&& info) override {
    if (info.status == ReaderDiscoveryInfo::DISCOVERED_READER) {
      line("r", info.info.topicName().to_string(), info.info.typeName().to_string(), hex(info.info.m_qos.m_userData));
    }
  }
  void on_participant_discovery(DomainParticipant*, ParticipantDiscoveryInfo&& info) override {
    if (info.status == ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
      line("p", info.info.m_participantName.to_string(), "-", hex(info.info.m_userData));
    }
  }

 private:
  std::mutex m_;
  void line(const char* kind, const std::string& a, const std::string& b, const std::string& ud) {
    std::lock_guard<std::mutex> g(m_);
    std::printf("%s\t%s\t%s\t%s\n", kind, a.c_str(), b.c_str(), ud.c_str());
    std::fflush(stdout);
  }
};

int main(int argc, char** argv) {
  int seconds = argc > 1 ? std::atoi(argv[1]) : 10;
  const char* dom = std::getenv("ROS_DOMAIN_ID");
  int domain = dom ? std::atoi(dom) : 0;
  Listener listener;
  DomainParticipantQos pqos = PARTICIPANT_QOS_DEFAULT;
  pqos.name("typehash_listener");
  DomainParticipant* dp =
      DomainParticipantFactory::get_instance()->create_participant(domain, pqos, &listener, StatusMask::none());
  if (dp == nullptr) {
    std::fprintf(stderr, "typehash_listener: cannot create the participant\n");
    return 2;
  }
  std::this_thread::sleep_for(std::chrono::seconds(seconds));
  dp->set_listener(nullptr);
  DomainParticipantFactory::get_instance()->delete_participant(dp);
  return 0;
}
