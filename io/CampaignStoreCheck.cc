#include "CampaignStoreCheck.h"

#include <hdf5.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstring>

#include "Error.h"
#include "Hdf5.h"

namespace sgf {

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
  return StoreState::SameCampaign;
}

const char* toString(StoreState s) { return s == StoreState::Absent ? "absent" : "same campaign"; }

}  // namespace sgf
