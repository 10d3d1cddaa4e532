#include "CampaignStoreCheck.h"

#include <hdf5.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "CostEstimate.h"
#include "Error.h"
#include "Hdf5.h"

namespace sgf {

namespace {

// The first place two settings records differ, as "key.key[i]: a in the store, b now"; "" when they
// agree. Numbers agree to 1e-12 relative, so a store resumed on a machine whose libm rounds a derived
// time step in the last bit is still its own.
std::string firstDifference(const nlohmann::json& was, const nlohmann::json& now, const std::string& at) {
  const auto here = [&] { return (at.empty() ? std::string("(root)") : at) + ": " + was.dump() + " in the store, " + now.dump() + " now"; };
  if (was.is_number() && now.is_number()) {
    const double a = was.get<double>(), b = now.get<double>();
    return a == b || std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b)) ? "" : here();
  }
  if (was.type() != now.type()) return here();
  if (was.is_object()) {
    for (auto it = was.begin(); it != was.end(); ++it) {
      const std::string key = at.empty() ? it.key() : at + "." + it.key();
      if (!now.contains(it.key())) return key + ": " + it.value().dump() + " in the store, absent now";
      const std::string d = firstDifference(it.value(), now[it.key()], key);
      if (!d.empty()) return d;
    }
    for (auto it = now.begin(); it != now.end(); ++it)
      if (!was.contains(it.key())) return (at.empty() ? it.key() : at + "." + it.key()) + ": absent in the store, " + it.value().dump() + " now";
    return "";
  }
  if (was.is_array()) {
    if (was.size() != now.size()) return here();
    for (std::size_t i = 0; i < was.size(); ++i) {
      const std::string d = firstDifference(was[i], now[i], at + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  return was == now ? "" : here();
}

}  // namespace

StoreState inspectStore(const CampaignSpec& spec) {
  const std::string& store = spec.storePath;
  const std::string accepted =
      "a store path that does not exist yet or holds this campaign's own store (change campaign.output, "
      "pass --output, or move the file away)";
  struct stat st {};
  if (::stat(store.c_str(), &st) != 0) {
    if (errno == ENOENT) return StoreState::Absent;
    badInput(store + ": the store path of campaign " + spec.sourcePath +
             " cannot be examined: " + std::strerror(errno) + "; accepted: " + accepted);
  }
  if (S_ISDIR(st.st_mode))
    badInput(store + ": the store path of campaign " + spec.sourcePath + " is a directory; accepted: " + accepted);

  const h5::Quiet quiet;  // a probe of a foreign file is not an HDF5 error
  const htri_t isHdf5 = S_ISREG(st.st_mode) ? H5Fis_hdf5(store.c_str()) : 0;
  if (isHdf5 < 0)
    badInput(store + ": the store path of campaign " + spec.sourcePath +
             " exists and cannot be read; accepted: " + accepted);
  if (isHdf5 == 0)
    badInput(store + ": exists and is not an HDF5 file, so it is no store of campaign " + spec.sourcePath +
             "; accepted: " + accepted);

  const h5::Id file = h5::file(H5Fopen(store.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.ok()) {
    const std::string cause = h5::errorCause();
    badInput(store + ": an HDF5 file that cannot be opened for reading (" + (cause.empty() ? "" : cause + "; ") +
             "campaign " + spec.sourcePath + "); accepted: " + accepted);
  }
  std::string text;
  if (!h5::readStringAttribute(file.get(), kCampaignYamlAttribute, text))
    badInput(store + ": an HDF5 file without a string attribute '" + kCampaignYamlAttribute +
             "' at its root, so it is no store of campaign " + spec.sourcePath + "; accepted: " + accepted);
  if (text != spec.sourceText)
    badInput(store + ": the store of a different campaign (its '" + kCampaignYamlAttribute +
             "' differs from the text of " + spec.sourcePath + "); accepted: " + accepted);
  // The same text can name packing files whose content changed: the store remembers their fingerprints.
  std::string fingerprints;
  h5::readStringAttribute(file.get(), kPackingFingerprintsAttribute, fingerprints);
  if (fingerprints != packingFingerprints(spec))
    badInput(store + ": the packing files of campaign " + spec.sourcePath +
             " are not the ones the store was made from (their fingerprints differ); accepted: the same files, or "
             "another store (--output)");
  std::string recorded;
  if (h5::readStringAttribute(file.get(), kCampaignSettingsAttribute, recorded)) {
    const nlohmann::json was = nlohmann::json::parse(recorded, nullptr, false);
    const std::string now = settingsRecord(spec, estimateCost(spec));
    const std::string difference =
        was.is_discarded() ? "the store's record cannot be read" : firstDifference(was, nlohmann::json::parse(now), "");
    if (!difference.empty()) {
      std::string version, revision;
      h5::readStringAttribute(file.get(), "sgf_version", version);
      h5::readStringAttribute(file.get(), "git_revision", revision);
      badInput(store + ": the store of campaign " + spec.sourcePath + " was made by sgf-mc " + version + " (git " +
               revision + ") with other resolved settings than this version gives the same text (" + difference +
               "): a default changed between the versions, and resuming would mix two definitions in one store; "
               "accepted: resume it with the version that made it, or start another store (--output)");
    }
  }
  return StoreState::SameCampaign;
}

const char* toString(StoreState s) { return s == StoreState::Absent ? "absent" : "same campaign"; }

}  // namespace sgf
