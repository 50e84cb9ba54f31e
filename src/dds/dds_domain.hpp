// Creating the DDS participant: plain, or with DDS Security.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <string>

#include "config/daemon_config.hpp"

namespace rt {

// The Cyclone XML fragment that enables the builtin security plugins with the
// given files, or "" when security is off.
std::string security_xml(const DdsSecurityConfig& security);

// Creates a participant on `domain_id`. CYCLONEDDS_URI is honoured; with
// security on, its settings are combined with the security fragment.
// Throws std::runtime_error with Cyclone's message on failure.
dds_entity_t create_participant(int domain_id, const DdsSecurityConfig& security);

// Deletes a participant made by create_participant, and its domain if no
// other participant is left in it. The explicit domain that security needs
// outlives its participants otherwise: its threads (the receive thread
// decrypting packets) still run when the process exits, and OpenSSL's exit
// handlers pull the crypto state from under them (a segfault at exit).
void delete_participant(dds_entity_t participant) noexcept;

// QoS of the topics, shared by the publisher and the subscribers (docs/dds-interface.md).
// Every one has the data representation XCDR2 (the encoding of
// appendable types).
dds_qos_t* objects_qos();      // reliable, keep last 1, volatile
dds_qos_t* diagnostics_qos();  // reliable, keep last 1, transient local
dds_qos_t* points_qos();       // best effort, keep last 1, volatile
dds_qos_t* zone_stats_qos();   // reliable, keep last 1 per instance (zone, interval), transient local
dds_qos_t* events_qos();       // reliable, keep all within kEventsHistory samples, volatile
inline constexpr int kEventsHistory = 1000;

// The DDS name of a QoS policy (a dds_qos_policy_id_t), as an incompatible-QoS
// status reports it in last_policy_id: e.g. "RELIABILITY", or
// "TYPE_CONSISTENCY_ENFORCEMENT" (the reader's type cannot take the writer's).
const char* qos_policy_name(std::uint32_t id) noexcept;

// Throws std::runtime_error("what: <cyclone error>") when rc < 0.
dds_entity_t dds_check(dds_entity_t rc, const std::string& what);

}  // namespace rt
