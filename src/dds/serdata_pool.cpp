#include "dds/serdata_pool.hpp"

// Cyclone's serdata/sertype interface (public headers of the C API, 0.10.x).
// Only the generic parts of struct ddsi_serdata / ddsi_sertype are read here;
// the default serdata (struct ddsi_serdata_default) is handled only through
// the library's own functions: its layout in the installed header depends on
// DDS_NDEBUG (a debug field the Debian library was built without; the
// CycloneDDS CMake target defines it for its users, a build without it
// would compute other offsets than the library's).
#include <dds/ddsc/dds_loan_api.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_serdata_default.h>
#include <dds/ddsi/ddsi_sertype.h>
#include <dds/ddsrt/atomics.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <thread>

namespace rt {
namespace {

ddsi_serdata_default* as_default(ddsi_serdata* d) noexcept { return reinterpret_cast<ddsi_serdata_default*>(d); }

// Owns a QoS object for the scope.
struct Qos {
  dds_qos_t* q = dds_create_qos();
  Qos() = default;
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  ~Qos() { dds_delete_qos(q); }
};

// Deletes an entity (and its children) at the end of the scope.
struct Entity {
  dds_entity_t e = 0;
  Entity() = default;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity() {
    if (e > 0) dds_delete(e);
  }
};

// Retries `f` every millisecond for up to a second.
template <class F> bool eventually(F f) {
  for (int i = 0; i < 1000; ++i) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

}  // namespace

SerdataPool::SerdataPool(dds_entity_t participant, dds_entity_t topic, dds_entity_t writer, const char* type_name,
                         const void* prototype, std::size_t initial_slots, std::size_t max_slots)
    : writer_(writer), prototype_(prototype), max_slots_(std::max<std::size_t>(max_slots, 1)) {
  const ddsi_sertype* type = find_writer_type(participant, topic, type_name);
  if (type == nullptr) return;
  type_ = type;
  slots_.reserve(max_slots_);  // never reallocated on the write path
  for (std::size_t i = 0; i < std::min(std::max<std::size_t>(initial_slots, 1), max_slots_); ++i) {
    if (!add_slot()) break;
  }
  if (slots_.empty()) {
    type_ = nullptr;
    inactive_reason_ = "serialising the prototype sample failed";
  }
}

SerdataPool::~SerdataPool() {
  // A serdata Cyclone still holds is freed by Cyclone when it lets go of it
  // (the writer's deletion at the latest); the type is alive until then.
  for (ddsi_serdata* d : slots_) ddsi_serdata_unref(d);
}

// The sertype that the writer serialises with. Cyclone 0.10 has no call that
// returns it (dds_get_entity_sertype came later), so it is read from a sample
// of the same topic: a probe writer and reader of the topic, in a partition of
// their own (no other endpoint matches them, nothing reaches the network but
// their discovery), with the writer's data representation, exchange one
// sample in process; the sample's serdata names its type. The checks below
// make sure that this is the type the writer itself uses (the topic's own,
// not one derived for another data representation); otherwise the pool stays
// off and every write is a plain dds_write.
const ddsi_sertype* SerdataPool::find_writer_type(dds_entity_t participant, dds_entity_t topic, const char* type_name) {
  if (dds_is_shared_memory_available(writer_)) {
    // dds_write would hand the sample to iceoryx for the readers on this
    // host; a serdata of our own carries no iceoryx chunk and would not reach them.
    inactive_reason_ = "the writer uses shared memory (iceoryx)";
    return nullptr;
  }
  Qos wqos;
  if (dds_get_qos(writer_, wqos.q) < 0) {
    inactive_reason_ = "cannot read the writer's QoS";
    return nullptr;
  }
  uint32_t nrep = 0;
  dds_data_representation_id_t* reps = nullptr;
  if (!dds_qget_data_representation(wqos.q, &nrep, &reps) || nrep == 0) {
    dds_free(reps);
    inactive_reason_ = "the writer's QoS has no data representation";
    return nullptr;
  }
  const dds_data_representation_id_t rep = reps[0];
  Qos rqos;
  dds_qset_data_representation(rqos.q, nrep, reps);
  dds_free(reps);
  dds_reliability_kind_t rel = DDS_RELIABILITY_RELIABLE;
  dds_duration_t max_blocking = DDS_MSECS(10);
  (void)dds_qget_reliability(wqos.q, &rel, &max_blocking);
  dds_qset_reliability(rqos.q, rel, max_blocking);
  dds_qset_history(rqos.q, DDS_HISTORY_KEEP_LAST, 1);

  const std::string partition = "roadside-tracker.serdata-pool-probe." + std::to_string(getpid()) + "." + std::to_string(writer_);
  Qos pqos;
  dds_qset_partition1(pqos.q, partition.c_str());
  Entity pub, sub;
  pub.e = dds_create_publisher(participant, pqos.q, nullptr);
  sub.e = dds_create_subscriber(participant, pqos.q, nullptr);
  if (pub.e < 0 || sub.e < 0) {
    inactive_reason_ = "cannot create the probe publisher/subscriber";
    return nullptr;
  }
  const dds_entity_t pw = dds_create_writer(pub.e, topic, wqos.q, nullptr);
  const dds_entity_t pr = dds_create_reader(sub.e, topic, rqos.q, nullptr);
  if (pw < 0 || pr < 0) {
    inactive_reason_ = "cannot create the probe writer/reader";
    return nullptr;
  }
  const bool matched = eventually([&] {
    dds_publication_matched_status_t st{};
    return dds_get_publication_matched_status(pw, &st) >= 0 && st.current_count > 0;
  });
  if (!matched || dds_write(pw, prototype_) < 0) {
    inactive_reason_ = "the probe writer and reader did not meet";
    return nullptr;
  }
  ddsi_serdata* sample = nullptr;
  dds_sample_info_t info{};
  if (!eventually([&] { return dds_takecdr(pr, &sample, 1, &info, 0) == 1; })) {
    inactive_reason_ = "the probe sample did not arrive";
    return nullptr;
  }
  const ddsi_sertype* type = sample->type;
  const bool same_ops = sample->ops == type->serdata_ops;
  ddsi_serdata_unref(sample);

  const ddsi_serdata_ops* want_ops = rep == DDS_DATA_REPRESENTATION_XCDR2 ? &ddsi_serdata_ops_xcdr2 : &ddsi_serdata_ops_cdr;
  if (type->ops != &ddsi_sertype_ops_default || !same_ops) {
    inactive_reason_ = "the topic does not use Cyclone's default sertype";
  } else if (std::strcmp(type->type_name, type_name) != 0) {
    inactive_reason_ = "the probe sample has another type";
  } else if (type->base_sertype != nullptr || type->serdata_ops != want_ops) {
    // A type derived for another data representation belongs to one endpoint
    // only: the writer's would be another object.
    inactive_reason_ = "the writer's data representation differs from the topic's";
  } else {
    return type;
  }
  return nullptr;
}

// A serdata made by the type's own from_sample (as dds_write makes it), kept.
bool SerdataPool::add_slot() {
  ddsi_serdata* d = ddsi_serdata_from_sample(type_, SDK_DATA, prototype_);
  if (d == nullptr) return false;
  if (d->type != type_ || d->ops != type_->serdata_ops || d->kind != SDK_DATA) {
    ddsi_serdata_unref(d);
    return false;
  }
  slots_.push_back(d);
  return true;
}

// A serdata whose only reference is the pool's, or null.
ddsi_serdata** SerdataPool::free_slot() noexcept {
  const std::size_t n = slots_.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = (next_ + k) % n;
    if (ddsrt_atomic_ld32(&slots_[i]->refc) == 1) {
      // Everyone else's last access (a send, a retransmit, a reader's copy)
      // happened before their release of the reference.
      ddsrt_atomic_fence_acq();
      next_ = (i + 1) % n;
      return &slots_[i];
    }
  }
  if (n < max_slots_ && add_slot()) {
    next_ = 0;
    return &slots_.back();
  }
  return nullptr;
}

dds_return_t SerdataPool::write(const void* sample) noexcept {
  ddsi_serdata** slot = active() ? free_slot() : nullptr;
  if (slot == nullptr) {
    ++fallback_writes_;
    return dds_write(writer_, sample);
  }
  // Serialise into the serdata's own buffer from its start, as from_sample
  // does; the buffer only grows (a realloc of the serdata, which only the pool
  // holds now) if the sample is larger than any before.
  ddsi_serdata_default* d = as_default(*slot);
  dds_ostream_t os;
  dds_ostream_from_serdata_default(&os, d);
  if (!dds_stream_write_sample(&os, sample, reinterpret_cast<const ddsi_sertype_default*>(type_))) {
    // Not handed to Cyclone; the next write refills it.
    return DDS_RETCODE_BAD_PARAMETER;
  }
  dds_ostream_add_to_serdata_default(&os, &d);
  *slot = &d->c;
  // The key (and its hash) are the prototype's: every sample carries it.
  // dds_writecdr consumes one reference (it sets the time stamp and status).
  ddsi_serdata_ref(*slot);
  const dds_return_t rc = dds_writecdr(writer_, *slot);
  if (rc == DDS_RETCODE_BAD_PARAMETER || rc == DDS_RETCODE_ALREADY_DELETED || rc == DDS_RETCODE_ILLEGAL_OPERATION) {
    ddsi_serdata_unref(*slot);  // the writer was not found: the reference was not taken
  }
  ++pooled_writes_;
  return rc;
}

}  // namespace rt
