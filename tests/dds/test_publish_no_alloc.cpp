// DdsPublisher::publish_objects, a real Cyclone write on a loopback domain:
// no heap allocation per write once warm (the allocator is interposed by the
// benchmark's hook, so Cyclone's C allocations count too), the reused
// serdatas carry every list intact to a reader, and a sample that a reader
// still holds is never overwritten (the pool falls back to dds_write).
#include <catch2/catch.hpp>
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"
#include "dds/dds_publisher.hpp"
#include "dds/dds_subscriber.hpp"
#include "dds_test_support.hpp"
#include "process.hpp"
#include "roadside.h"

namespace {

using rt::test::eventually;
using rt::test::loopback_config;

// A list whose every field depends on (seq, object index).
rt::ObjectList make_list(std::uint64_t seq, std::size_t n) {
  rt::ObjectList l;
  l.frame_seq = seq;
  l.sensor_stamp_ns = 1'700'000'000'000'000'000LL + static_cast<std::int64_t>(seq) * 100'000'000LL;
  l.objects.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    rt::TrackedObject& o = l.objects[i];
    const double b = static_cast<double>(seq) * 1000.0 + static_cast<double>(i);
    o.id = static_cast<std::uint32_t>(seq * 100 + i);
    for (std::size_t k = 0; k < o.state.size(); ++k) o.state[k] = b + 0.1 * static_cast<double>(k);
    for (std::size_t k = 0; k < o.covariance.size(); ++k) o.covariance[k] = b - 0.01 * static_cast<double>(k);
    o.z = b + 0.5;
    o.dims = {4.5, 1.8, b};
    o.dims_std = {0.1, 0.2, 0.3};
    o.existence = 0.9;
    o.class_smoothed = {0.1, 0.1, 0.1, 0.5, 0.1, 0.1};
    o.object_class = rt::ObjectClass::kCar;
    o.age_s = b * 0.5;
    o.since_update_s = 0.1;
    o.num_points = static_cast<std::uint32_t>(i + 7);
    o.map_x = -b;
    o.map_y = b * 2.0;
    o.map_yaw = 0.25;
    o.lat = 48.1;
    o.lon = 11.5 + static_cast<double>(i) * 1e-6;
  }
  return l;
}

void check_same(const rt::ObjectList& got, const rt::ObjectList& want) {
  REQUIRE(got.frame_seq == want.frame_seq);
  CHECK(got.sensor_stamp_ns == want.sensor_stamp_ns);
  REQUIRE(got.objects.size() == want.objects.size());
  for (std::size_t i = 0; i < got.objects.size(); ++i) {
    const rt::TrackedObject& a = got.objects[i];
    const rt::TrackedObject& b = want.objects[i];
    CHECK(a.id == b.id);
    CHECK(a.state == b.state);
    CHECK(a.covariance == b.covariance);
    CHECK(a.z == b.z);
    CHECK(a.dims == b.dims);
    CHECK(a.dims_std == b.dims_std);
    CHECK(a.class_smoothed == b.class_smoothed);
    CHECK(a.object_class == b.object_class);
    CHECK(a.age_s == b.age_s);
    CHECK(a.num_points == b.num_points);
    CHECK(a.map_x == b.map_x);
    CHECK(a.map_y == b.map_y);
    CHECK(a.lon == b.lon);
  }
}

constexpr std::size_t kMaxObjects = 64;

}  // namespace

TEST_CASE("dds: publish_objects allocates nothing per write once warm", "[dds][alloc]") {
  const rt::DdsConfig cfg = loopback_config(31);
  rt::DdsPublisher pub(cfg, "alloc-test-node", kMaxObjects);
  REQUIRE(pub.objects_pool_off_reason().empty());
  // Lists of several lengths up to the maximum (and one longer, cut), made before counting.
  std::vector<rt::ObjectList> lists;
  for (std::size_t n : {0, 5, 64, 30, 1, 47, 64, 70, 12}) lists.push_back(make_list(lists.size() + 1, n));
  std::int64_t now = 1'700'000'000'000'000'000LL;
  for (int k = 0; k < 20; ++k) REQUIRE(pub.publish_objects(lists[static_cast<std::size_t>(k) % lists.size()], now++, 1.0));

  const std::uint64_t a0 = rt::bench::thread_allocations();
  for (int k = 0; k < 300; ++k) pub.publish_objects(lists[static_cast<std::size_t>(k) % lists.size()], now++, 1.0);
  const std::uint64_t a1 = rt::bench::thread_allocations();
  CHECK(pub.write_errors() == 0);
  CHECK(pub.objects_fallback_writes() == 0);
  CHECK(pub.objects_pooled_writes() == 320);
  if (!rt::bench::allocation_hook_active()) {
    WARN("allocation counting is off in sanitizer builds; the release build checks the count");
    return;
  }
  CHECK(a1 - a0 == 0);
}

TEST_CASE("dds: a reader in process receives every pooled list intact", "[dds][alloc]") {
  const rt::DdsConfig cfg = loopback_config(32);
  rt::DdsPublisher pub(cfg, "pool-reader-node", kMaxObjects);
  rt::DdsSubscriber sub(cfg);
  REQUIRE(eventually([&] { return sub.matched_object_writers() > 0; }));
  std::int64_t now = 1'700'000'000'000'000'000LL;
  for (std::uint64_t seq = 1; seq <= 40; ++seq) {
    const rt::ObjectList sent = make_list(seq, (seq * 7) % (kMaxObjects + 1));
    REQUIRE(pub.publish_objects(sent, now++, 2.5));
    bool got = false;
    for (int tries = 0; tries < 100 && !got; ++tries) {
      sub.poll(
          std::chrono::milliseconds(20),
          [&](const roadside_ObjectList& m) {
            CHECK(std::string(m.sensor_id) == "pool-reader-node");
            CHECK(m.latency_ms == 2.5);
            rt::ObjectList l;
            rt::object_list_from_dds(m, l);
            check_same(l, sent);
            got = true;
          },
          [](const roadside_Diagnostics&) {});
    }
    REQUIRE(got);
  }
  CHECK(pub.objects_fallback_writes() == 0);
}

TEST_CASE("dds: samples a reader still holds are never overwritten, the pool falls back to dds_write", "[dds][alloc]") {
  const rt::DdsConfig cfg = loopback_config(33);
  rt::DdsPublisher pub(cfg, "pool-hold-node", kMaxObjects);
  REQUIRE(pub.objects_pool_off_reason().empty());
  // A reader in process that takes the serialised samples and keeps them:
  // each holds a reference to the publisher's serdata (local delivery shares it).
  const dds_entity_t pp = dds_create_participant(static_cast<dds_domainid_t>(cfg.domain_id), nullptr, nullptr);
  REQUIRE(pp > 0);
  const dds_entity_t topic = dds_create_topic(pp, &roadside_ObjectList_desc, cfg.objects_topic.c_str(), nullptr, nullptr);
  REQUIRE(topic > 0);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));
  const dds_entity_t reader = dds_create_reader(pp, topic, q, nullptr);
  dds_delete_qos(q);
  REQUIRE(reader > 0);
  REQUIRE(eventually([&] {
    dds_subscription_matched_status_t st{};
    return dds_get_subscription_matched_status(reader, &st) >= 0 && st.current_count > 0;
  }));

  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info{};
  std::int64_t now = 1'700'000'000'000'000'000LL;
  std::uint64_t seq = 1;
  // Long lists first (taken and let go), so that the shorter ones below reuse longer buffers.
  for (; seq <= 4; ++seq) {
    REQUIRE(pub.publish_objects(make_list(seq, kMaxObjects), now++, 1.0));
    REQUIRE(eventually([&] { return dds_takecdr(reader, &sd, 1, &info, 0) == 1; }));
    ddsi_serdata_unref(sd);
  }
  const std::uint64_t pooled_before = pub.objects_pooled_writes();
  std::vector<std::pair<ddsi_serdata*, rt::ObjectList>> held;
  for (; held.size() < rt::DdsPublisher::kObjectsPoolMax + 2; ++seq) {
    const rt::ObjectList sent = make_list(seq, 3 + held.size());
    REQUIRE(pub.publish_objects(sent, now++, 1.0));
    REQUIRE(eventually([&] { return dds_takecdr(reader, &sd, 1, &info, 0) == 1; }));
    held.emplace_back(sd, sent);
  }
  // Every serdata of the pool is held: the writes past the cap went the plain way.
  CHECK(pub.objects_pool_slots() == rt::DdsPublisher::kObjectsPoolMax);
  CHECK(pub.objects_pooled_writes() - pooled_before == rt::DdsPublisher::kObjectsPoolMax);
  CHECK(pub.objects_fallback_writes() == 2);
  // ... and each held sample still has its own content, in the very bytes,
  // key and hash that dds_write makes of it (Cyclone's from_sample).
  for (auto& [d, sent] : held) {
    roadside_ObjectList m{};
    REQUIRE(ddsi_serdata_to_sample(d, &m, nullptr, nullptr));
    rt::ObjectList l;
    rt::object_list_from_dds(m, l);
    check_same(l, sent);
    ddsi_serdata* ref = ddsi_serdata_from_sample(d->type, SDK_DATA, &m);
    REQUIRE(ref != nullptr);
    const std::uint32_t size = ddsi_serdata_size(d);
    REQUIRE(ddsi_serdata_size(ref) == size);
    std::vector<unsigned char> got(size), want(size);
    ddsi_serdata_to_ser(d, 0, size, got.data());
    ddsi_serdata_to_ser(ref, 0, size, want.data());
    CHECK(got == want);
    CHECK(d->hash == ref->hash);
    CHECK(ddsi_serdata_eqkey(d, ref));
    ddsi_keyhash_t kh_got{}, kh_want{};
    ddsi_serdata_get_keyhash(d, &kh_got, false);
    ddsi_serdata_get_keyhash(ref, &kh_want, false);
    CHECK(std::memcmp(kh_got.value, kh_want.value, sizeof kh_got.value) == 0);
    ddsi_serdata_unref(ref);
    dds_sample_free(&m, &roadside_ObjectList_desc, DDS_FREE_CONTENTS);
    ddsi_serdata_unref(d);
  }
  // Released: the pool takes over again.
  const std::uint64_t fallbacks = pub.objects_fallback_writes();
  for (int k = 0; k < 5; ++k, ++seq) REQUIRE(pub.publish_objects(make_list(seq, 3), now++, 1.0));
  CHECK(pub.objects_fallback_writes() == fallbacks);
  dds_delete(pp);
}
