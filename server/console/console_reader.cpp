#include "server/console/console_reader.hpp"

#include <stdexcept>

#include "rivermap/map_changes.h"
#include "rivermap/relocalization.h"
#include "rivermap/status.h"
#include "rivermap/tiles.h"
#include "server/console/fleet_view.hpp"

namespace rivermap::console {

namespace {

// Takes every valid sample of `reader` and hands each to `accept` (as a Message); returns how many.
template <typename Message, typename Accept>
std::size_t takeAll(dds_entity_t reader, Accept&& accept) {
  constexpr int kBatch = 32;
  void* samples[kBatch] = {nullptr};
  dds_sample_info_t infos[kBatch];
  std::size_t taken = 0;
  for (int n; (n = dds_take(reader, samples, infos, kBatch, kBatch)) > 0;) {
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      accept(*static_cast<const Message*>(samples[i]));
      ++taken;
    }
    dds_return_loan(reader, samples, n);
  }
  return taken;
}

}  // namespace

ConsoleReader::ConsoleReader(dds_domainid_t domain, const std::string& profile_xml,
                             const std::filesystem::path& security_folder)
    : participant_(domain, profile_xml, security_folder) {
  status_ = participant_.createReader(dds::Topic::kBoatStatus, dds::kEveryBoatPartition);
  pose_ = participant_.createReader(dds::Topic::kBoatPose, dds::kEveryBoatPartition);
  fleet_ = participant_.createReader(dds::Topic::kFleetStatus, dds::kFleetPartition);
  server_ = participant_.createReader(dds::Topic::kServerStatus, dds::kFleetPartition);
  correction_ = participant_.createReader(dds::Topic::kCorrection, dds::kEveryBoatPartition);
  catalog_ = participant_.createReader(dds::Topic::kTileCatalog, dds::kFleetPartition);
  map_changes_ = participant_.createReader(dds::Topic::kMapChanges, dds::kFleetPartition);
  waitset_ = dds_create_waitset(participant_.handle());
  if (waitset_ < 0) throw std::runtime_error("console: cannot create a DDS waitset: " + dds::ddsError(waitset_));
  for (dds_entity_t reader : {status_, pose_, fleet_, server_, correction_, catalog_, map_changes_}) {
    const dds_entity_t condition = dds_create_readcondition(reader, DDS_ANY_STATE);
    dds_waitset_attach(waitset_, condition, reader);
  }
}

ConsoleReader::~ConsoleReader() {
  if (waitset_ > 0) dds_delete(waitset_);
}

void ConsoleReader::wait(dds_duration_t timeout) { dds_waitset_wait(waitset_, nullptr, 0, timeout); }

std::size_t ConsoleReader::takeInto(FleetView& view, double host_s) {
  std::size_t taken = 0;
  taken += takeAll<rivermap_msg_BoatStatus>(status_, [&](const auto& m) { view.onBoatStatus(m, host_s); });
  taken += takeAll<rivermap_msg_BoatPose>(pose_, [&](const auto& m) { view.onBoatPose(m, host_s); });
  taken += takeAll<rivermap_msg_FleetEntry>(fleet_, [&](const auto& m) { view.onFleetEntry(m, host_s); });
  taken += takeAll<rivermap_msg_ServerStatus>(server_, [&](const auto& m) { view.onServerStatus(m, host_s); });
  taken += takeAll<rivermap_msg_Correction>(correction_, [&](const auto& m) { view.onCorrection(m, host_s); });
  taken += takeAll<rivermap_msg_TileCatalog>(catalog_, [&](const auto& m) { view.onCatalog(m, host_s); });
  taken += takeAll<rivermap_msg_MapChangeList>(map_changes_, [&](const auto& m) { view.onMapChanges(m, host_s); });
  return taken;
}

}  // namespace rivermap::console
