// refused_reader DOMAIN TOPIC: a transient-local reader of the object lists
// (which are volatile: every writer refuses it) in a process of its own, for
// tests/dds/test_reader_refusals.cpp. Prints "refused" once its own status
// says so, then waits until it is ended (60 s at most).
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "dds/dds_domain.hpp"
#include "roadside.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: refused_reader DOMAIN TOPIC\n");
    return 2;
  }
  const dds_entity_t pp = dds_create_participant(static_cast<dds_domainid_t>(std::atoi(argv[1])), nullptr, nullptr);
  const dds_entity_t topic = dds_create_topic(pp, &roadside_ObjectList_desc, argv[2], nullptr, nullptr);
  dds_qos_t* q = rt::objects_qos();
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  const dds_entity_t reader = dds_create_reader(pp, topic, q, nullptr);
  dds_delete_qos(q);
  if (pp < 0 || topic < 0 || reader < 0) {
    std::fprintf(stderr, "refused_reader: cannot create the reader\n");
    return 1;
  }
  bool told = false;
  for (int i = 0; i < 600; ++i) {
    dds_requested_incompatible_qos_status_t st{};
    if (!told && dds_get_requested_incompatible_qos_status(reader, &st) >= 0 && st.total_count > 0) {
      std::printf("refused\n");
      std::fflush(stdout);
      told = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  dds_delete(pp);
  return told ? 0 : 1;
}
