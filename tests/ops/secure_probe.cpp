// secure_probe: a minimal DDS publisher or subscriber of the daemon's
// roadside_objects topic (roadside::ObjectList from idl/roadside.idl), for
// checking a DDS Security configuration end to end. Security comes entirely
// from the Cyclone configuration (CYCLONEDDS_URI), as it will for the daemon.
//
//   secure_probe pub SECONDS MARKER   writes an ObjectList every 50 ms, key MARKER
//   secure_probe sub SECONDS MARKER   counts ObjectLists with key MARKER
//
// Security comes either from the Cyclone configuration (CYCLONEDDS_URI with a
// <Security> element) or, when RT_SEC_IDENTITY_CA is set, from participant QoS
// properties (the OMG "dds.sec.*" names), one per key of the daemon's
// dds.security config section: RT_SEC_IDENTITY_CA, RT_SEC_IDENTITY_CERTIFICATE,
// RT_SEC_IDENTITY_KEY, RT_SEC_PERMISSIONS_CA, RT_SEC_GOVERNANCE,
// RT_SEC_PERMISSIONS (plain paths). QoS properties override the XML.
// Domain: RT_DDS_DOMAIN (default 0). Prints one "result: ..." line.
// Exit: 0 ran, 2 participant refused, 3 topic/reader/writer refused, 1 usage.
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "roadside.h"

namespace {

// Deletes the participant (if any) before returning: Cyclone's exit-time
// clean-up of a participant whose entities security refused crashes (0.10.2).
int refused(const char* what, dds_return_t rc, int code, dds_entity_t participant = 0) {
  std::printf("result: %s refused: %s\n", what, dds_strretcode(rc));
  std::fflush(stdout);
  if (participant > 0) dds_delete(participant);
  return code;
}

// The participant QoS of DDS Security from plain file paths; nullptr when
// RT_SEC_IDENTITY_CA is unset (security then comes from the XML, or is off).
dds_qos_t* security_qos() {
  const char* identity_ca = std::getenv("RT_SEC_IDENTITY_CA");
  if (identity_ca == nullptr || *identity_ca == '\0') return nullptr;
  dds_qos_t* qos = dds_create_qos();
  const auto file = [](const char* env) {
    const char* path = std::getenv(env);
    return std::string("file:") + (path ? path : "");
  };
  // The builtin plugins; Debian's Cyclone finds them in its private libdir.
  dds_qset_prop(qos, "dds.sec.auth.library.path", "dds_security_auth");
  dds_qset_prop(qos, "dds.sec.auth.library.init", "init_authentication");
  dds_qset_prop(qos, "dds.sec.auth.library.finalize", "finalize_authentication");
  dds_qset_prop(qos, "dds.sec.crypto.library.path", "dds_security_crypto");
  dds_qset_prop(qos, "dds.sec.crypto.library.init", "init_crypto");
  dds_qset_prop(qos, "dds.sec.crypto.library.finalize", "finalize_crypto");
  dds_qset_prop(qos, "dds.sec.access.library.path", "dds_security_ac");
  dds_qset_prop(qos, "dds.sec.access.library.init", "init_access_control");
  dds_qset_prop(qos, "dds.sec.access.library.finalize", "finalize_access_control");
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", file("RT_SEC_IDENTITY_CA").c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", file("RT_SEC_IDENTITY_CERTIFICATE").c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", file("RT_SEC_IDENTITY_KEY").c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", file("RT_SEC_PERMISSIONS_CA").c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", file("RT_SEC_GOVERNANCE").c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", file("RT_SEC_PERMISSIONS").c_str());
  return qos;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 || (std::strcmp(argv[1], "pub") != 0 && std::strcmp(argv[1], "sub") != 0)) {
    std::fprintf(stderr, "usage: secure_probe pub|sub SECONDS MARKER\n");
    return 1;
  }
  const bool publish = std::strcmp(argv[1], "pub") == 0;
  const double seconds = std::atof(argv[2]);  // [s]
  const std::string marker = argv[3];
  const char* domain_env = std::getenv("RT_DDS_DOMAIN");
  const auto domain = static_cast<dds_domainid_t>(domain_env ? std::atoi(domain_env) : 0);

  dds_qos_t* participant_qos = security_qos();
  const dds_entity_t participant = dds_create_participant(domain, participant_qos, nullptr);
  if (participant_qos != nullptr) dds_delete_qos(participant_qos);
  if (participant < 0) return refused("participant", participant, 2);
  const dds_entity_t topic = dds_create_topic(participant, &roadside_ObjectList_desc, "roadside_objects", nullptr, nullptr);
  if (topic < 0) return refused("topic", topic, 3, participant);

  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int count = 0;
  if (publish) {
    const dds_entity_t writer = dds_create_writer(participant, topic, qos, nullptr);
    dds_delete_qos(qos);
    if (writer < 0) return refused("writer", writer, 3, participant);
    roadside_ObjectList sample{};
    std::snprintf(sample.sensor_id, sizeof sample.sensor_id, "%s", marker.c_str());
    while (std::chrono::steady_clock::now() < deadline) {
      sample.frame_seq = static_cast<uint64_t>(count);
      if (dds_write(writer, &sample) == DDS_RETCODE_OK) ++count;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    dds_publication_matched_status_t matched{};
    dds_get_publication_matched_status(writer, &matched);
    std::printf("result: published %d, matched readers %u\n", count, matched.total_count);
  } else {
    const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
    dds_delete_qos(qos);
    if (reader < 0) return refused("reader", reader, 3, participant);
    void* samples[8] = {};
    dds_sample_info_t infos[8];
    while (std::chrono::steady_clock::now() < deadline) {
      const dds_return_t n = dds_take(reader, samples, infos, 8, 8);
      for (dds_return_t i = 0; i < n; ++i) {
        const auto* list = static_cast<const roadside_ObjectList*>(samples[i]);
        if (infos[i].valid_data && marker == list->sensor_id) ++count;
      }
      if (n > 0) dds_return_loan(reader, samples, n);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::printf("result: received %d\n", count);
  }
  dds_delete(participant);
  return 0;
}
