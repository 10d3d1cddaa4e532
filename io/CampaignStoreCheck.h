#pragma once
// Before a campaign touches its store: a path that already exists must be this campaign's own store
// (bad input never creates or changes a store: exit code 2, README.md "The command line"). Reads only; the store's writer
// comes with the farm.
#include <string>

#include "Campaign.h"

namespace sgf {

enum class StoreState {
  Absent,        // nothing at the path: a run would create the store
  SameCampaign,  // an HDF5 file whose root attribute campaign_yaml equals the campaign's text: a run resumes
};

/// The root attribute holding the campaign file's verbatim text.
inline constexpr const char* kCampaignYamlAttribute = "campaign_yaml";
inline constexpr const char* kPackingFingerprintsAttribute = "packing_fingerprints";  // sample.packing (absent: none)
/// The resolved settings the store was made with (settingsRecord, io/CostEstimate.h; absent in stores
/// made before it was recorded, which resume on their text alone).
inline constexpr const char* kCampaignSettingsAttribute = "campaign_settings";

/// Throws sgf::Error(BadInput), naming the store and the campaign file, when the store path exists and
/// is not an HDF5 file, is an HDF5 file without a string attribute campaign_yaml at its root, or holds
/// a different campaign text, or the same text whose resolved settings this version makes different
/// (a default changed since the store was made: resuming would mix two definitions in one store).
/// Never creates, opens for writing or modifies any file.
StoreState inspectStore(const CampaignSpec& spec);

const char* toString(StoreState s);

}  // namespace sgf
