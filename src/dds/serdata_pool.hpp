// Writes the samples of one DDS writer without a heap allocation per write
// once warm: a few serialised samples (Cyclone "serdatas" of the writer's own
// type) are made once and reused through dds_writecdr, instead of dds_write,
// which makes a new serdata, a new CDR buffer and a new key buffer every time.
//
// The bytes on the wire are Cyclone's own: the serdatas are made by the
// type's from_sample (so the key, the hash and the encoding header are
// exactly those of dds_write) and re-filled by dds_stream_write_sample, the
// serialiser dds_write uses. Readers see no difference.
//
// Reuse is by reference count: the pool holds one reference to each serdata;
// Cyclone takes its own while the sample is in the writer's history, in
// flight or in a local reader's cache. A serdata is refilled only when the
// pool's reference is the last one, so a sample that may still be
// retransmitted is never touched. If every serdata is still held (a slow
// reliable reader) and the pool is at its cap, the write falls back to plain
// dds_write (counted), never waits.
#pragma once

#include <dds/dds.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

struct ddsi_serdata;
struct ddsi_sertype;

namespace rt {

class SerdataPool {
 public:
  // writer: a writer of `topic` in `participant` with the data type named
  // type_name. prototype: a sample as large as the largest that will be
  // written (the buffers are sized by it), with the key that every later
  // sample carries (the pool's serdatas keep this key). initial_slots are
  // made now, more (up to max_slots) when Cyclone still holds all of them.
  // Never throws for lack of the pool: active() is then false and write()
  // is plain dds_write.
  SerdataPool(dds_entity_t participant, dds_entity_t topic, dds_entity_t writer, const char* type_name, const void* prototype,
              std::size_t initial_slots, std::size_t max_slots);
  // Drops the pool's references; must run before the writer is deleted
  // (Cyclone frees a serdata it still holds when it lets go of it).
  ~SerdataPool();
  SerdataPool(const SerdataPool&) = delete;
  SerdataPool& operator=(const SerdataPool&) = delete;

  // Writes one sample with the prototype's key. The return code is that of
  // dds_writecdr (or dds_write on the fallback path). One writing thread:
  // the pool itself is not locked (Cyclone's side is, by the references).
  dds_return_t write(const void* sample) noexcept;

  bool active() const noexcept { return type_ != nullptr; }
  // Why the pool is not active (empty when it is).
  const std::string& inactive_reason() const noexcept { return inactive_reason_; }
  std::size_t slots() const noexcept { return slots_.size(); }
  std::uint64_t pooled_writes() const noexcept { return pooled_writes_; }
  std::uint64_t fallback_writes() const noexcept { return fallback_writes_; }

 private:
  const ddsi_sertype* find_writer_type(dds_entity_t participant, dds_entity_t topic, const char* type_name);
  bool add_slot();
  ddsi_serdata** free_slot() noexcept;

  dds_entity_t writer_;
  const void* prototype_;
  const ddsi_sertype* type_ = nullptr;
  std::vector<ddsi_serdata*> slots_;  // one reference each is the pool's
  std::size_t max_slots_;
  std::size_t next_ = 0;  // round robin: the slot written last is tried last
  std::string inactive_reason_;
  std::uint64_t pooled_writes_ = 0;
  std::uint64_t fallback_writes_ = 0;
};

}  // namespace rt
