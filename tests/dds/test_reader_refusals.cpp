// DdsPublisher counts the readers its writers refuse (incompatible QoS), a
// real Cyclone domain on loopback; a matching reader and a reader in another
// partition are not refusals. DdsSubscriber reports its own refused readers.
#include <catch2/catch.hpp>
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <csignal>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "dds/dds_domain.hpp"
#include "dds/dds_publisher.hpp"
#include "dds/dds_subscriber.hpp"
#include "dds_test_support.hpp"
#include "process.hpp"
#include "roadside.h"

namespace {

using rt::test::eventually;
using rt::test::loopback_config;

// A reader of the object lists with the topic's QoS, changed by `tweak`, in `partition` ("" = default).
struct Reader {
  dds_entity_t participant = 0;
  dds_entity_t reader = 0;
  template <class F> Reader(const rt::DdsConfig& cfg, F tweak, const char* partition = "") {
    participant = dds_create_participant(static_cast<dds_domainid_t>(cfg.domain_id), nullptr, nullptr);
    const dds_entity_t topic =
        dds_create_topic(participant, &roadside_ObjectList_desc, cfg.objects_topic.c_str(), nullptr, nullptr);
    dds_qos_t* sq = dds_create_qos();
    if (*partition != '\0') dds_qset_partition1(sq, partition);
    const dds_entity_t subscriber = dds_create_subscriber(participant, sq, nullptr);
    dds_delete_qos(sq);
    dds_qos_t* q = rt::objects_qos();
    tweak(q);
    reader = dds_create_reader(subscriber, topic, q, nullptr);
    dds_delete_qos(q);
  }
  ~Reader() { dds_delete(participant); }
  bool matched() const {
    dds_subscription_matched_status_t st{};
    return dds_get_subscription_matched_status(reader, &st) >= 0 && st.current_count > 0;
  }
  std::uint32_t refused() const {
    dds_requested_incompatible_qos_status_t st{};
    return dds_get_requested_incompatible_qos_status(reader, &st) >= 0 ? st.total_count : 0;
  }
};

}  // namespace

TEST_CASE("dds: a reader asking for more than the writer offers is a counted refusal, a matching one is not", "[dds][refusals]") {
  const rt::DdsConfig cfg = loopback_config(41);
  rt::DdsPublisher pub(cfg, "refusal-node", 4);
  {
    const Reader ok(cfg, [](dds_qos_t*) {});
    REQUIRE(ok.reader > 0);
    REQUIRE(eventually([&] { return ok.matched(); }));
    const Reader other_partition(
        cfg, [](dds_qos_t*) {}, "elsewhere");
    REQUIRE(other_partition.reader > 0);
    // A transient-local reader of the volatile object lists asks for more than the writer offers.
    const Reader durable(cfg, [](dds_qos_t* q) { dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL); });
    REQUIRE(eventually([&] { return pub.reader_refusals() > 0; }));
    CHECK(durable.refused() > 0);
    CHECK_FALSE(durable.matched());
    // The other partition's reader met the writer too (its own status says so), and is not counted.
    REQUIRE(eventually([&] { return other_partition.refused() > 0; }));
    CHECK(pub.reader_refusals() == 1);
    CHECK(pub.reader_refusal_reports() >= 1);
  }
}

TEST_CASE("dds: the diagnostics' reader_refusals counts distinct refused readers, not Cyclone's reports", "[dds][refusals]") {
  const rt::DdsConfig cfg = loopback_config(43);
  rt::DdsPublisher pub(cfg, "distinct-node", 4);
  const auto durable = [](dds_qos_t* q) { dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL); };
  const Reader first(cfg, durable);
  const Reader second(cfg, durable);
  REQUIRE(first.reader > 0);
  REQUIRE(second.reader > 0);
  REQUIRE(eventually([&] { return first.refused() > 0 && second.refused() > 0; }));
  REQUIRE(eventually([&] { return pub.reader_refusals() == 2; }));
  const Reader matching(cfg, [](dds_qos_t*) {});
  REQUIRE(eventually([&] { return matching.matched(); }));
  CHECK(pub.reader_refusals() == 2);
  CHECK_FALSE(first.matched());
  CHECK_FALSE(second.matched());
}

// The reader's process stops for longer than its lease: the node drops it,
// rediscovers it (the same GUID) when it continues, and Cyclone reports the
// refusal again. Still one refused reader.
TEST_CASE("dds: a refused reader rediscovered after its lease expired is still one refused reader", "[dds][refusals]") {
  const rt::DdsConfig cfg = loopback_config(44);
  rt::DdsPublisher pub(cfg, "retry-node", 4);
  auto env = rt::test::loopback_dds_env();
  env["CYCLONEDDS_URI"] += ",<Discovery><LeaseDuration>1 s</LeaseDuration></Discovery>";
  // tests/dds/refused_reader.cpp: a transient-local reader of the object lists, on a lease of 1 s.
  rt::test::Child child({rt::test::binary("tests/dds/refused_reader"), std::to_string(cfg.domain_id), cfg.objects_topic}, env);
  REQUIRE(child.wait_for_line("refused", std::chrono::seconds(30)));
  REQUIRE(eventually([&] { return pub.reader_refusals() == 1; }));
  REQUIRE(pub.reader_refusal_reports() == 1);
  // The node's view of the child's participant: gone after the lease, back after SIGCONT.
  const dds_entity_t participants =
      dds_create_reader(dds_create_participant(static_cast<dds_domainid_t>(cfg.domain_id), nullptr, nullptr),
                        DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
  REQUIRE(participants > 0);
  const auto alive = [&] {
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_read(participants, samples, infos, 16, 16);
    int count = 0;
    for (dds_return_t i = 0; i < n; ++i) count += infos[i].valid_data && infos[i].instance_state == DDS_IST_ALIVE ? 1 : 0;
    if (n > 0) dds_return_loan(participants, samples, n);
    return count;
  };
  const int with_child = alive();
  REQUIRE(kill(child.pid(), SIGSTOP) == 0);
  const bool dropped = eventually([&] { return alive() < with_child; }, 15000);
  REQUIRE(kill(child.pid(), SIGCONT) == 0);
  REQUIRE(dropped);
  REQUIRE(eventually([&] { return pub.reader_refusal_reports() >= 2; }, 20000));
  WARN("Cyclone's reports of the refusal: " << pub.reader_refusal_reports() << "; refused readers: " << pub.reader_refusals());
  CHECK(pub.reader_refusals() == 1);
  dds_delete(dds_get_participant(participants));
}

TEST_CASE("dds: DdsSubscriber names the topic and the policy when a writer refuses its reader", "[dds][refusals]") {
  const rt::DdsConfig cfg = loopback_config(42);
  rt::DdsSubscriber sub(cfg);
  CHECK(sub.new_refusals().empty());
  // A best-effort writer of the object lists: the subscriber's reliable reader is refused.
  const dds_entity_t pp = dds_create_participant(static_cast<dds_domainid_t>(cfg.domain_id), nullptr, nullptr);
  const dds_entity_t topic = dds_create_topic(pp, &roadside_ObjectList_desc, cfg.objects_topic.c_str(), nullptr, nullptr);
  dds_qos_t* q = rt::objects_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  REQUIRE(dds_create_writer(pp, topic, q, nullptr) > 0);
  dds_delete_qos(q);
  std::vector<std::string> refusals;
  REQUIRE(eventually([&] {
    refusals = sub.new_refusals();
    return !refusals.empty();
  }));
  REQUIRE(refusals.size() == 1);
  CHECK(refusals[0] == "a writer of roadside_objects refused this reader: incompatible QoS policy RELIABILITY");
  CHECK(sub.new_refusals().empty());  // reported once
  dds_delete(pp);
}
