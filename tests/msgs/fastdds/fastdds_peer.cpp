// eProsima Fast DDS 2.9 (C++) side of the live interop test; the mirror of
// msgs/src/bin/seat_msgs_interop and tests/msgs/cyclone_peer.py.
//
// Types come from seat_msgs.idl through fastddsgen (their DDS names are ROS 2's). The cases are
// the committed golden fixtures (tests/msgs/fixtures/<Type>.<case>.bin, Cyclone's bytes):
//   - publish: each fixture is decoded by Fast CDR into the generated type and published on
//     rt/interop/peer_to_rust/<Type> (one case per type per 50 ms round);
//   - receive: each sample from rt/interop/rust_to_peer/<Type> is re-encoded by Fast CDR and
//     must equal one fixture byte for byte (a bit-exact check of every field).
// QoS per type as msgs/src/qos.rs chooses for the topic carrying it.
//
// Usage: fastdds_peer FIXTURE_DIR [TIMEOUT_S] [LINGER_S]   (ROS_DOMAIN_ID honoured)
// Exit 0 when every case arrived bit-exact, nothing else arrived, and LINGER_S passed since.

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
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;

static std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    std::fprintf(stderr, "fastdds: cannot read %s\n", path.c_str());
    std::exit(2);
  }
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

static std::string hex(const std::vector<uint8_t>& b, size_t n = 96) {
  std::string s;
  char buf[3];
  for (size_t i = 0; i < b.size() && i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%02x", b[i]);
    s += buf;
  }
  return s;
}

// The QoS of msgs/src/qos.rs for the topic carrying this type.
static void qos_for(const std::string& name, DataWriterQos& w, DataReaderQos& r) {
  ReliabilityQosPolicyKind rel = RELIABLE_RELIABILITY_QOS;
  DurabilityQosPolicyKind dur = VOLATILE_DURABILITY_QOS;
  int depth = 10;
  if (name == "SeatState" || name == "BodyAccelerations") {  // REP 2003 sensor data
    rel = BEST_EFFORT_RELIABILITY_QOS;
    depth = 5;
  } else if (name == "YieldForceCommand") {
    depth = 1;
  } else if (name == "InjuryAssessment") {
    dur = TRANSIENT_LOCAL_DURABILITY_QOS;
    depth = 1;
  } else if (name == "Clock") {
    rel = BEST_EFFORT_RELIABILITY_QOS;
    depth = 1;
  }
  w.reliability().kind = rel;
  r.reliability().kind = rel;
  w.durability().kind = dur;
  r.durability().kind = dur;
  w.history().kind = KEEP_LAST_HISTORY_QOS;
  r.history().kind = KEEP_LAST_HISTORY_QOS;
  w.history().depth = depth;
  r.history().depth = depth;
  // Plain CDR (XCDR1), what ROS 2 and RustDDS use.
  w.representation().m_value = {XCDR_DATA_REPRESENTATION};
  r.type_consistency().representation.m_value = {XCDR_DATA_REPRESENTATION};
}

struct PairBase {
  std::string name;
  std::vector<std::string> case_names{"typical", "awkward"};
  std::vector<std::vector<uint8_t>> fixtures;
  std::set<std::string> received;
  int mismatches = 0;
  virtual ~PairBase() = default;
  virtual void publish(size_t round) = 0;
  virtual void drain() = 0;
  bool done() const { return received.size() == case_names.size(); }
};

template <class PST>
struct Pair : PairBase {
  using T = typename PST::type;
  PST pst;  // used only to (de)serialise; the participant has its own registered instance
  std::vector<T> cases;
  DataWriter* writer = nullptr;
  DataReader* reader = nullptr;

  Pair(DomainParticipant* dp, Publisher* pub, Subscriber* sub, const std::string& n, const std::string& dir) {
    name = n;
    TypeSupport ts(new PST());
    ts.register_type(dp);
    for (auto& c : case_names) {
      auto bytes = read_file(dir + "/" + name + "." + c + ".bin");
      SerializedPayload_t p(static_cast<uint32_t>(bytes.size()));
      std::memcpy(p.data, bytes.data(), bytes.size());
      p.length = static_cast<uint32_t>(bytes.size());
      T v;
      if (!pst.deserialize(&p, &v)) {
        std::fprintf(stderr, "fastdds: cannot decode fixture %s.%s\n", name.c_str(), c.c_str());
        std::exit(2);
      }
      cases.push_back(v);
      fixtures.push_back(bytes);
    }
    DataWriterQos wq = DATAWRITER_QOS_DEFAULT;
    DataReaderQos rq = DATAREADER_QOS_DEFAULT;
    qos_for(name, wq, rq);
    Topic* out = dp->create_topic("rt/interop/peer_to_rust/" + name, ts.get_type_name(), TOPIC_QOS_DEFAULT);
    Topic* in = dp->create_topic("rt/interop/rust_to_peer/" + name, ts.get_type_name(), TOPIC_QOS_DEFAULT);
    writer = pub->create_datawriter(out, wq);
    reader = sub->create_datareader(in, rq);
    if (!out || !in || !writer || !reader) {
      std::fprintf(stderr, "fastdds: cannot create entities for %s\n", name.c_str());
      std::exit(2);
    }
  }

  void publish(size_t round) override {
    T v = cases[round % cases.size()];
    writer->write(&v);
  }

  void drain() override {
    T s;
    SampleInfo info;
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      SerializedPayload_t p(pst.getSerializedSizeProvider(&s)());
      if (!pst.serialize(&s, &p)) {
        ++mismatches;
        std::fprintf(stderr, "fastdds: cannot re-encode a %s sample\n", name.c_str());
        continue;
      }
      std::vector<uint8_t> b(p.data, p.data + p.length);
      bool hit = false;
      for (size_t i = 0; i < fixtures.size(); ++i) {
        if (b == fixtures[i]) {
          hit = true;
          if (received.insert(case_names[i]).second)
            std::printf("fastdds: received %s.%s bit-exact\n", name.c_str(), case_names[i].c_str());
        }
      }
      if (!hit) {
        ++mismatches;
        std::fprintf(stderr, "fastdds: MISMATCH %s: %s...\n", name.c_str(), hex(b).c_str());
      }
    }
    std::fflush(stdout);
  }
};

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: fastdds_peer FIXTURE_DIR [TIMEOUT_S] [LINGER_S]\n");
    return 2;
  }
  std::string dir = argv[1];
  double timeout = argc > 2 ? std::atof(argv[2]) : 40.0;
  double linger = argc > 3 ? std::atof(argv[3]) : 3.0;
  const char* d = std::getenv("ROS_DOMAIN_ID");
  int domain = d ? std::atoi(d) : 0;

  auto* factory = DomainParticipantFactory::get_instance();
  DomainParticipant* dp = factory->create_participant(domain, PARTICIPANT_QOS_DEFAULT);
  if (!dp) {
    std::fprintf(stderr, "fastdds: cannot create participant\n");
    return 2;
  }
  Publisher* pub = dp->create_publisher(PUBLISHER_QOS_DEFAULT);
  Subscriber* sub = dp->create_subscriber(SUBSCRIBER_QOS_DEFAULT);

  namespace bi = builtin_interfaces::msg::dds_;
  namespace sm = std_msgs::msg::dds_;
  namespace rg = rosgraph_msgs::msg::dds_;
  namespace seat = seat_msgs::msg::dds_;
  std::vector<std::unique_ptr<PairBase>> pairs;
  pairs.emplace_back(new Pair<bi::Time_PubSubType>(dp, pub, sub, "Time", dir));
  pairs.emplace_back(new Pair<sm::Header_PubSubType>(dp, pub, sub, "Header", dir));
  pairs.emplace_back(new Pair<rg::Clock_PubSubType>(dp, pub, sub, "Clock", dir));
  pairs.emplace_back(new Pair<seat::SeatState_PubSubType>(dp, pub, sub, "SeatState", dir));
  pairs.emplace_back(new Pair<seat::BodyAccelerations_PubSubType>(dp, pub, sub, "BodyAccelerations", dir));
  pairs.emplace_back(new Pair<seat::YieldForceCommand_PubSubType>(dp, pub, sub, "YieldForceCommand", dir));
  pairs.emplace_back(new Pair<seat::SegmentPeak_PubSubType>(dp, pub, sub, "SegmentPeak", dir));
  pairs.emplace_back(new Pair<seat::InjuryMeasure_PubSubType>(dp, pub, sub, "InjuryMeasure", dir));
  pairs.emplace_back(new Pair<seat::InjuryAssessment_PubSubType>(dp, pub, sub, "InjuryAssessment", dir));

  using clk = std::chrono::steady_clock;
  auto start = clk::now();
  auto secs = [](clk::duration x) { return std::chrono::duration<double>(x).count(); };
  bool all_done = false;
  clk::time_point done_at;
  auto next_round = start;
  size_t round = 0;
  while (true) {
    auto now = clk::now();
    if (now >= next_round) {
      for (auto& p : pairs) p->publish(round);
      ++round;
      next_round = now + std::chrono::milliseconds(50);
    }
    for (auto& p : pairs) p->drain();
    bool done = true;
    for (auto& p : pairs) done = done && p->done();
    if (done && !all_done) {
      all_done = true;
      done_at = now;
      std::printf("fastdds: all cases from rust received after %.2f s\n", secs(now - start));
    }
    if (all_done && secs(now - done_at) >= linger) break;
    if (secs(now - start) >= timeout) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }

  int passed = 0, failed = 0;
  for (auto& p : pairs) {
    if (p->done() && p->mismatches == 0) {
      ++passed;
    } else {
      ++failed;
      std::string missing;
      for (auto& c : p->case_names)
        if (!p->received.count(c)) missing += c + " ";
      std::fprintf(stderr, "fastdds: %s from rust: missing [%s], %d mismatching\n", p->name.c_str(),
                   missing.c_str(), p->mismatches);
    }
  }
  std::printf("interop fastdds<-rust: %d types passed, %d failed\n", passed, failed);
  std::fflush(stdout);
  dp->delete_contained_entities();
  factory->delete_participant(dp);
  return failed == 0 ? 0 : 1;
}
