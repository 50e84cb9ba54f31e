/* release_probe: a publisher or subscriber of roadside_objects and
 * roadside_diagnostics built, like a third party's, with plain idlc from a
 * version of the IDL (tests/idl/idl_contract_check.sh). With RT_NEXT_RELEASE
 * it is built from the next release's IDL (one trailing field more in
 * TrackedObject, ObjectList and Diagnostics) and sets or prints those fields.
 * The QoS is the README's table.
 *
 *   release_probe pub DOMAIN SECONDS   node "probe-node": an object list every
 *                                      100 ms (frame k: objects 7 and 8 at
 *                                      x 1.5 and 2.5, cars), diagnostics at
 *                                      start and every second (frames_processed
 *                                      k, reader_refusals 3)
 *   release_probe sub DOMAIN SECONDS   one line per received sample
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "roadside.h"

#ifdef RT_NEXT_RELEASE
enum { kNextList = 42, kNextDiagnostics = 4242 };
static const double kNextObject = 42.5;
#endif

static dds_qos_t* topic_qos(dds_durability_kind_t durability) {
  const dds_data_representation_id_t xcdr2 = DDS_DATA_REPRESENTATION_XCDR2;
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, durability);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_data_representation(qos, 1, &xcdr2);
  return qos;
}

static dds_entity_t endpoint(dds_entity_t pp, int publish, const dds_topic_descriptor_t* desc, const char* name,
                             dds_durability_kind_t durability) {
  dds_qos_t* qos = topic_qos(durability);
  const dds_entity_t topic = dds_create_topic(pp, desc, name, NULL, NULL);
  const dds_entity_t e = publish ? dds_create_writer(pp, topic, qos, NULL) : dds_create_reader(pp, topic, qos, NULL);
  dds_delete_qos(qos);
  if (e < 0) {
    fprintf(stderr, "release_probe: %s of %s: %s\n", publish ? "writer" : "reader", name, dds_strretcode(e));
    exit(1);
  }
  return e;
}

static void publish(dds_entity_t objects, dds_entity_t diagnostics, dds_time_t end) {
  roadside_TrackedObject obj[2];
  memset(obj, 0, sizeof obj);
  for (int i = 0; i < 2; ++i) {
    obj[i].track_id = 7u + (uint32_t)i;
    obj[i].state[0] = 1.5 + i;
    obj[i].object_class = roadside_CLASS_CAR;
#ifdef RT_NEXT_RELEASE
    obj[i].next_object_value = kNextObject;
#endif
  }
  roadside_ObjectList list;
  memset(&list, 0, sizeof list);
  strcpy(list.sensor_id, "probe-node");
  list.objects._buffer = obj;
  list.objects._length = list.objects._maximum = 2;
  roadside_Diagnostics diag;
  memset(&diag, 0, sizeof diag);
  strcpy(diag.sensor_id, "probe-node");
  diag.sensor_state = roadside_SENSOR_OK;
  diag.reader_refusals = 3;
#ifdef RT_NEXT_RELEASE
  list.next_list_value = kNextList;
  diag.next_diagnostics_value = kNextDiagnostics;
#endif
  for (uint64_t k = 1; dds_time() < end; ++k) {
    list.frame_seq = k;
    list.sensor_stamp_ns = dds_time();
    dds_write(objects, &list);
    if (k % 10 == 1) {
      diag.stamp_ns = dds_time();
      diag.frames_processed = k;
      dds_write(diagnostics, &diag);
    }
    dds_sleepfor(DDS_MSECS(100));
  }
}

static void subscribe(dds_entity_t objects, dds_entity_t diagnostics, dds_time_t end) {
  while (dds_time() < end) {
    void* samples[1] = {NULL};
    dds_sample_info_t info;
    while (dds_take(objects, samples, &info, 1, 1) == 1) {
      const roadside_ObjectList* m = samples[0];
      if (info.valid_data) {
        printf("objects %s frame=%llu objects=%u", m->sensor_id, (unsigned long long)m->frame_seq, m->objects._length);
#ifdef RT_NEXT_RELEASE
        if (m->objects._length > 0) printf(" next_object_value=%g", m->objects._buffer[0].next_object_value);
        printf(" next_list_value=%u", m->next_list_value);
#endif
        printf("\n");
      }
      dds_return_loan(objects, samples, 1);
    }
    while (dds_take(diagnostics, samples, &info, 1, 1) == 1) {
      const roadside_Diagnostics* d = samples[0];
      if (info.valid_data) {
        printf("diagnostics %s frames_processed=%llu reader_refusals=%llu", d->sensor_id, (unsigned long long)d->frames_processed,
               (unsigned long long)d->reader_refusals);
#ifdef RT_NEXT_RELEASE
        printf(" next_diagnostics_value=%llu", (unsigned long long)d->next_diagnostics_value);
#endif
        printf("\n");
      }
      dds_return_loan(diagnostics, samples, 1);
    }
    fflush(stdout);
    dds_sleepfor(DDS_MSECS(20));
  }
}

int main(int argc, char** argv) {
  if (argc != 4 || (strcmp(argv[1], "pub") != 0 && strcmp(argv[1], "sub") != 0)) {
    fprintf(stderr, "usage: release_probe pub|sub DOMAIN SECONDS\n");
    return 2;
  }
  const int pub = strcmp(argv[1], "pub") == 0;
  const dds_entity_t pp = dds_create_participant((dds_domainid_t)atoi(argv[2]), NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "release_probe: participant: %s\n", dds_strretcode(pp));
    return 1;
  }
  const dds_entity_t objects = endpoint(pp, pub, &roadside_ObjectList_desc, "roadside_objects", DDS_DURABILITY_VOLATILE);
  const dds_entity_t diagnostics =
      endpoint(pp, pub, &roadside_Diagnostics_desc, "roadside_diagnostics", DDS_DURABILITY_TRANSIENT_LOCAL);
  const dds_time_t end = dds_time() + (dds_duration_t)(atof(argv[3]) * 1e9);
  if (pub) publish(objects, diagnostics, end);
  else subscribe(objects, diagnostics, end);
  dds_delete(pp);
  return 0;
}
