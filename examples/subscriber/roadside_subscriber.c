/* A traffic centre's subscriber of a roadside-tracker node, in plain C, built
 * from idl/roadside.idl alone:
 *
 *   idlc roadside.idl
 *   cc -o roadside_subscriber roadside_subscriber.c roadside.c -I. -lddsc
 *
 * roadside_subscriber [DOMAIN [SECONDS]]: prints one line per object list
 * and per diagnostics sample, until SECONDS have passed (0 or none: until
 * Ctrl-C). The reader QoS is the README's table ("The DDS interface"). A
 * writer that refuses one of these readers (a QoS or a type that does not
 * match) is printed as a "refused" line with the policy's id.
 */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>

#include "dds/dds.h"
#include "roadside.h"

static volatile sig_atomic_t stop = 0;
static void on_signal(int sig) {
  (void)sig;
  stop = 1;
}

static dds_entity_t make_reader(dds_entity_t pp, const dds_topic_descriptor_t* desc, const char* name,
                                dds_durability_kind_t durability) {
  const dds_data_representation_id_t xcdr2 = DDS_DATA_REPRESENTATION_XCDR2;
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, durability);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_data_representation(qos, 1, &xcdr2);
  const dds_entity_t topic = dds_create_topic(pp, desc, name, NULL, NULL);
  const dds_entity_t reader = dds_create_reader(pp, topic, qos, NULL);
  dds_delete_qos(qos);
  if (reader < 0) {
    fprintf(stderr, "roadside_subscriber: reader of %s: %s\n", name, dds_strretcode(reader));
    exit(1);
  }
  return reader;
}

/* Policy ids: dds/ddsc/dds_public_qosdefs.h (11 reliability, 2 durability,
 * 24 type consistency: the types differ, 25 data representation). A writer
 * in another partition (10) is not meant for this reader: no refusal. */
static void report_refusal(dds_entity_t reader, const char* name) {
  dds_requested_incompatible_qos_status_t st;
  if (dds_get_requested_incompatible_qos_status(reader, &st) == 0 && st.total_count_change > 0 &&
      st.last_policy_id != DDS_PARTITION_QOS_POLICY_ID)
    printf("refused %s: incompatible QoS policy %d\n", name, (int)st.last_policy_id);
}

int main(int argc, char** argv) {
  const dds_domainid_t domain = argc > 1 ? (dds_domainid_t)atoi(argv[1]) : 0;
  const double seconds = argc > 2 ? atof(argv[2]) : 0.0;
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);

  const dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "roadside_subscriber: participant: %s\n", dds_strretcode(pp));
    return 1;
  }
  const dds_entity_t objects = make_reader(pp, &roadside_ObjectList_desc, "roadside_objects", DDS_DURABILITY_VOLATILE);
  const dds_entity_t diagnostics =
      make_reader(pp, &roadside_Diagnostics_desc, "roadside_diagnostics", DDS_DURABILITY_TRANSIENT_LOCAL);
  const dds_entity_t waitset = dds_create_waitset(pp);
  dds_waitset_attach(waitset, dds_create_readcondition(objects, DDS_ANY_STATE), objects);
  dds_waitset_attach(waitset, dds_create_readcondition(diagnostics, DDS_ANY_STATE), diagnostics);

  const dds_time_t end = seconds > 0 ? dds_time() + (dds_duration_t)(seconds * 1e9) : DDS_NEVER;
  while (!stop && dds_time() < end) {
    dds_waitset_wait(waitset, NULL, 0, DDS_MSECS(100));
    void* samples[1] = {NULL};
    dds_sample_info_t info;
    while (dds_take(objects, samples, &info, 1, 1) == 1) {
      const roadside_ObjectList* m = samples[0];
      if (info.valid_data) {
        printf("objects %s frame=%llu stamp_ns=%lld objects=%u", m->sensor_id, (unsigned long long)m->frame_seq,
               (long long)m->sensor_stamp_ns, m->objects._length);
        if (m->objects._length > 0)
          printf(" first_id=%u x=%.3f class=%d", m->objects._buffer[0].track_id, m->objects._buffer[0].state[0],
                 (int)m->objects._buffer[0].object_class);
        printf("\n");
      }
      dds_return_loan(objects, samples, 1);
    }
    while (dds_take(diagnostics, samples, &info, 1, 1) == 1) {
      const roadside_Diagnostics* d = samples[0];
      if (info.valid_data)
        printf("diagnostics %s stamp_ns=%lld state=%d frames_processed=%llu reader_refusals=%llu\n", d->sensor_id,
               (long long)d->stamp_ns, (int)d->sensor_state, (unsigned long long)d->frames_processed,
               (unsigned long long)d->reader_refusals);
      dds_return_loan(diagnostics, samples, 1);
    }
    report_refusal(objects, "roadside_objects");
    report_refusal(diagnostics, "roadside_diagnostics");
    fflush(stdout);
  }
  dds_delete(pp);
  return 0;
}
