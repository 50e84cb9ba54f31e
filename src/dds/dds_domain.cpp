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
         "<IdentityCA>" + file(s.identity_ca) + "</IdentityCA>"
         "<IdentityCertificate>" + file(s.identity_certificate) + "</IdentityCertificate>"
         "<PrivateKey>" + file(s.identity_key) + "</PrivateKey>"
         "</Authentication>"
         "<AccessControl>"
         "<Library path=\"dds_security_ac\" initFunction=\"init_access_control\" finalizeFunction=\"finalize_access_control\"/>"
         "<PermissionsCA>" + file(s.permissions_ca) + "</PermissionsCA>"
         "<Governance>" + file(s.governance) + "</Governance>"
         "<Permissions>" + file(s.permissions) + "</Permissions>"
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
  return q;
}
}  // namespace

dds_qos_t* objects_qos() { return base_qos(DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_VOLATILE); }
dds_qos_t* diagnostics_qos() { return base_qos(DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL); }
dds_qos_t* points_qos() { return base_qos(DDS_RELIABILITY_BEST_EFFORT, DDS_DURABILITY_VOLATILE); }

}  // namespace rt
