#include "dds/dds_domain.hpp"

#include <cstdlib>
#include <stdexcept>

namespace rt {

dds_entity_t dds_check(dds_entity_t rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error(what + ": " + dds_strretcode(rc));
  return rc;
}

std::string security_xml(const DdsSecurityConfig& s) {
  if (!s.enabled()) return "";
  const auto file = [](const std::string& p) { return "file:" + p; };
  return "<Domain id=\"any\"><Security>"
         "<Authentication>"
         "<Library path=\"dds_security_auth\" initFunction=\"init_authentication\" finalizeFunction=\"finalize_authentication\"/>"
         "<IdentityCA>" +
         file(s.identity_ca) +
         "</IdentityCA>"
         "<IdentityCertificate>" +
         file(s.identity_certificate) +
         "</IdentityCertificate>"
         "<PrivateKey>" +
         file(s.identity_key) +
         "</PrivateKey>"
         "</Authentication>"
         "<AccessControl>"
         "<Library path=\"dds_security_ac\" initFunction=\"init_access_control\" finalizeFunction=\"finalize_access_control\"/>"
         "<PermissionsCA>" +
         file(s.permissions_ca) +
         "</PermissionsCA>"
         "<Governance>" +
         file(s.governance) +
         "</Governance>"
         "<Permissions>" +
         file(s.permissions) +
         "</Permissions>"
         "</AccessControl>"
         "<Cryptographic>"
         "<Library path=\"dds_security_crypto\" initFunction=\"init_crypto\" finalizeFunction=\"finalize_crypto\"/>"
         "</Cryptographic>"
         "</Security></Domain>";
}

dds_entity_t create_participant(int domain_id, const DdsSecurityConfig& security) {
  const auto id = static_cast<dds_domainid_t>(domain_id);
  if (security.enabled()) {
    // The explicit domain replaces the implicit one that reads CYCLONEDDS_URI,
    // so the user's configuration comes first, then the security fragment.
    std::string config;
    if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri != nullptr && *uri != '\0') {
      config = std::string(uri) + ",";
    }
    config += security_xml(security);
    const dds_entity_t domain = dds_create_domain(id, config.c_str());
    if (domain < 0 && domain != DDS_RETCODE_PRECONDITION_NOT_MET) {
      dds_check(domain, "creating DDS domain with security");
    }
  }
  return dds_check(dds_create_participant(id, nullptr, nullptr), "creating DDS participant");
}

void delete_participant(dds_entity_t participant) noexcept {
  if (participant <= 0) return;
  const dds_entity_t domain = dds_get_parent(participant);
  dds_delete(participant);
  // An implicit domain has gone with its last participant (the handle is
  // then invalid and get_children fails); an explicit one stays until deleted.
  dds_entity_t child = 0;
  if (domain > 0 && dds_get_children(domain, &child, 1) == 0) dds_delete(domain);
}

namespace {
dds_qos_t* base_qos(dds_reliability_kind_t reliability, dds_durability_kind_t durability) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, reliability, DDS_MSECS(10));
  dds_qset_durability(q, durability);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  const dds_data_representation_id_t xcdr2 = DDS_DATA_REPRESENTATION_XCDR2;
  dds_qset_data_representation(q, 1, &xcdr2);
  return q;
}
}  // namespace

dds_qos_t* objects_qos() { return base_qos(DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_VOLATILE); }
dds_qos_t* diagnostics_qos() { return base_qos(DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL); }
dds_qos_t* points_qos() { return base_qos(DDS_RELIABILITY_BEST_EFFORT, DDS_DURABILITY_VOLATILE); }
dds_qos_t* zone_stats_qos() { return base_qos(DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL); }
dds_qos_t* events_qos() {
  dds_qos_t* q = base_qos(DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(q, kEventsHistory, DDS_LENGTH_UNLIMITED, kEventsHistory);
  return q;
}

const char* qos_policy_name(std::uint32_t id) noexcept {
  switch (id) {
    case DDS_INVALID_QOS_POLICY_ID: return "INVALID";
    case DDS_USERDATA_QOS_POLICY_ID: return "USER_DATA";
    case DDS_DURABILITY_QOS_POLICY_ID: return "DURABILITY";
    case DDS_PRESENTATION_QOS_POLICY_ID: return "PRESENTATION";
    case DDS_DEADLINE_QOS_POLICY_ID: return "DEADLINE";
    case DDS_LATENCYBUDGET_QOS_POLICY_ID: return "LATENCY_BUDGET";
    case DDS_OWNERSHIP_QOS_POLICY_ID: return "OWNERSHIP";
    case DDS_OWNERSHIPSTRENGTH_QOS_POLICY_ID: return "OWNERSHIP_STRENGTH";
    case DDS_LIVELINESS_QOS_POLICY_ID: return "LIVELINESS";
    case DDS_TIMEBASEDFILTER_QOS_POLICY_ID: return "TIME_BASED_FILTER";
    case DDS_PARTITION_QOS_POLICY_ID: return "PARTITION";
    case DDS_RELIABILITY_QOS_POLICY_ID: return "RELIABILITY";
    case DDS_DESTINATIONORDER_QOS_POLICY_ID: return "DESTINATION_ORDER";
    case DDS_HISTORY_QOS_POLICY_ID: return "HISTORY";
    case DDS_RESOURCELIMITS_QOS_POLICY_ID: return "RESOURCE_LIMITS";
    case DDS_ENTITYFACTORY_QOS_POLICY_ID: return "ENTITY_FACTORY";
    case DDS_WRITERDATALIFECYCLE_QOS_POLICY_ID: return "WRITER_DATA_LIFECYCLE";
    case DDS_READERDATALIFECYCLE_QOS_POLICY_ID: return "READER_DATA_LIFECYCLE";
    case DDS_TOPICDATA_QOS_POLICY_ID: return "TOPIC_DATA";
    case DDS_GROUPDATA_QOS_POLICY_ID: return "GROUP_DATA";
    case DDS_TRANSPORTPRIORITY_QOS_POLICY_ID: return "TRANSPORT_PRIORITY";
    case DDS_LIFESPAN_QOS_POLICY_ID: return "LIFESPAN";
    case DDS_DURABILITYSERVICE_QOS_POLICY_ID: return "DURABILITY_SERVICE";
    case DDS_PROPERTY_QOS_POLICY_ID: return "PROPERTY";
    case DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID: return "TYPE_CONSISTENCY_ENFORCEMENT";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID: return "DATA_REPRESENTATION";
  }
  return "UNKNOWN";
}

}  // namespace rt
