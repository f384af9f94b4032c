#include "runtime/transport/cyclone/entities.hpp"

#include <fmt/format.h>
#include <cmath>
#include <map>
#include <mutex>
#include <utility>

namespace barsim::dds::cyclone {

dds_return_t check(dds_return_t rc, std::string_view what) {
  if (rc < 0) throw DdsError(fmt::format("{}: {}", what, dds_strretcode(rc)));
  return rc;
}

dds_return_t check(dds_return_t rc, std::string_view action, std::string_view topic) {
  if (rc < 0) throw DdsError(fmt::format("{} {}: {}", action, topic, dds_strretcode(rc)));
  return rc;
}

dds_duration_t duration_from_seconds(double seconds) {
  if (!std::isfinite(seconds) || seconds > 1e9) return DDS_INFINITY;
  if (seconds <= 0.0) return 0;
  return static_cast<dds_duration_t>(seconds * 1e9);
}

Entity::Entity(dds_entity_t handle, std::string_view what) : handle_(check(handle, what)) {}

Entity::~Entity() {
  if (handle_ > 0) dds_delete(handle_);  // failure here has nobody to report to
}

Entity::Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = std::exchange(other.handle_, 0);
  }
  return *this;
}

Qos::Qos() : qos_(dds_create_qos()) {
  if (qos_ == nullptr) throw DdsError("dds_create_qos: out of memory");
}

Qos::Qos(Qos&& other) noexcept : qos_(std::exchange(other.qos_, nullptr)) {}

Qos::~Qos() {
  if (qos_ != nullptr) dds_delete_qos(qos_);
}

Qos& Qos::reliable(double max_blocking_seconds) {
  dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, duration_from_seconds(max_blocking_seconds));
  return *this;
}

Qos& Qos::best_effort() {
  dds_qset_reliability(qos_, DDS_RELIABILITY_BEST_EFFORT, 0);
  return *this;
}

Qos& Qos::keep_all() {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  return *this;
}

Qos& Qos::keep_last(int32_t depth) {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}

Qos& Qos::transient_local() {
  dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
  return *this;
}

Qos& Qos::late_joiners_get_all() {
  dds_qset_durability_service(qos_, 0, DDS_HISTORY_KEEP_ALL, 1, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED);
  return *this;
}

Qos& Qos::durability_volatile() {
  dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
  return *this;
}

Qos& Qos::deadline(double seconds) {
  dds_qset_deadline(qos_, duration_from_seconds(seconds));
  return *this;
}

Qos& Qos::partition(const std::string& name) {
  dds_qset_partition1(qos_, name.c_str());
  return *this;
}

Qos& Qos::property(const std::string& name, const std::string& value) {
  dds_qset_prop(qos_, name.c_str(), value.c_str());
  return *this;
}

Qos& Qos::liveliness_automatic(double lease_seconds) {
  dds_qset_liveliness(qos_, DDS_LIVELINESS_AUTOMATIC, duration_from_seconds(lease_seconds));
  return *this;
}

namespace {

/// The domains this process has open, with their configurations.
struct OpenDomain {
  std::weak_ptr<Entity> entity;
  std::string config_xml;
};
std::mutex domains_mutex;
std::map<dds_domainid_t, OpenDomain> open_domains;

std::shared_ptr<Entity> open_domain(dds_domainid_t domain, const std::string& config_xml) {
  std::lock_guard lock(domains_mutex);
  OpenDomain& open = open_domains[domain];
  if (std::shared_ptr<Entity> existing = open.entity.lock()) {
    if (open.config_xml != config_xml) {
      throw DdsError(fmt::format("create DDS domain {}: this process has it open with another configuration", domain));
    }
    return existing;
  }
  auto created = std::make_shared<Entity>(dds_create_domain(domain, config_xml.c_str()),
                                          fmt::format("create DDS domain {}", domain));
  open = OpenDomain{created, config_xml};
  return created;
}

Qos participant_qos(double lease_seconds, const std::vector<std::pair<std::string, std::string>>& properties) {
  Qos qos;
  if (lease_seconds > 0.0) qos.liveliness_automatic(lease_seconds);  // Cyclone: the participant's lease
  for (const auto& [name, value] : properties) qos.property(name, value);
  return qos;
}

}  // namespace

DomainParticipant::DomainParticipant(dds_domainid_t domain, const std::string& config_xml, double lease_seconds,
                                     const std::vector<std::pair<std::string, std::string>>& properties)
    : domain_id_(domain),
      domain_(open_domain(domain, config_xml)),
      participant_(
          dds_create_participant(domain, participant_qos(lease_seconds, properties).get(), nullptr),
          fmt::format("create participant in domain {}{}", domain,
                      properties.empty() ? ""
                                         : " with DDS Security (refused by the security plugins: their reason is "
                                           "on the line before; identities made with barsim security init "
                                           "--domain N allow domain N only)")) {}

namespace {

Qos partition_qos(const std::string& name) {
  Qos qos;
  qos.partition(name);
  return qos;
}

}  // namespace

Partition::Partition(const DomainParticipant& participant, const std::string& name)
    : participant_(participant.handle()),
      name_(name),
      publisher_(dds_create_publisher(participant.handle(), partition_qos(name).get(), nullptr),
                 "create publisher in partition " + name),
      subscriber_(dds_create_subscriber(participant.handle(), partition_qos(name).get(), nullptr),
                  "create subscriber in partition " + name) {}

ReadCondition::ReadCondition(dds_entity_t reader)
    : entity_(dds_create_readcondition(reader, DDS_ANY_STATE), "create read condition") {}

GuardCondition::GuardCondition(const DomainParticipant& participant)
    : entity_(dds_create_guardcondition(participant.handle()), "create guard condition") {}

void GuardCondition::trigger() { check(dds_set_guardcondition(entity_.handle(), true), "set guard condition"); }

bool GuardCondition::triggered() const {
  bool value = false;
  check(dds_read_guardcondition(entity_.handle(), &value), "read guard condition");
  return value;
}

WaitSet::WaitSet(const DomainParticipant& participant)
    : entity_(dds_create_waitset(participant.handle()), "create waitset") {}

void WaitSet::attach(dds_entity_t condition, dds_attach_t token) {
  check(dds_waitset_attach(entity_.handle(), condition, token), "attach to waitset");
  ++attached_;
}

std::vector<dds_attach_t> WaitSet::wait(double timeout_seconds) {
  std::vector<dds_attach_t> triggered(attached_);
  const dds_return_t n = check(
      dds_waitset_wait(entity_.handle(), triggered.data(), triggered.size(), duration_from_seconds(timeout_seconds)),
      "wait on waitset");
  triggered.resize(static_cast<size_t>(n));
  return triggered;
}

}  // namespace barsim::dds::cyclone
