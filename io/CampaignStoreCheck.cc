#include "CampaignStoreCheck.h"

#include <hdf5.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "Error.h"
#include "Hdf5.h"

namespace sgf {

namespace {

class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// Reads a scalar string attribute, fixed or variable length; false when it is anything else.
bool readStringAttribute(hid_t file, const char* name, std::string& out) {
  if (H5Aexists(file, name) <= 0) return false;
  const Handle attr(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) return false;
  const Handle type(H5Aget_type(attr.get()), H5Tclose);
  const Handle space(H5Aget_space(attr.get()), H5Sclose);
  if (!type.ok() || !space.ok() || H5Tget_class(type.get()) != H5T_STRING) return false;
  if (H5Sget_simple_extent_npoints(space.get()) != 1) return false;
  // Read in the file's own string type (its character set and padding): HDF5 converts neither
  // between ASCII and UTF-8 nor, for variable-length strings, between those and fixed ones.
  const Handle memType(H5Tcopy(type.get()), H5Tclose);
  if (!memType.ok()) return false;
  if (H5Tis_variable_str(type.get()) > 0) {
    char* text = nullptr;
    if (H5Aread(attr.get(), memType.get(), &text) < 0 || !text) return false;
    out = text;
    H5free_memory(text);
    return true;
  }
  const std::size_t size = H5Tget_size(type.get());
  if (size == 0) return false;
  std::vector<char> buf(size + 1, '\0');
  if (H5Aread(attr.get(), memType.get(), buf.data()) < 0) return false;
  // Null-terminated, null-padded or space-padded: the text ends at the first NUL (space padding
  // would change the text, and no writer of ours uses it).
  out.assign(buf.data(), ::strnlen(buf.data(), size));
  return true;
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

  const Handle file(H5Fopen(store.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) {
    const std::string cause = h5::errorCause();
    badInput(store + ": an HDF5 file that cannot be opened for reading (" + (cause.empty() ? "" : cause + "; ") +
             "campaign " + spec.sourcePath + "); accepted: " + accepted);
  }
  std::string text;
  if (!readStringAttribute(file.get(), kCampaignYamlAttribute, text))
    badInput(store + ": an HDF5 file without a string attribute '" + kCampaignYamlAttribute +
             "' at its root, so it is no store of campaign " + spec.sourcePath + "; accepted: " + accepted);
  if (text != spec.sourceText)
    badInput(store + ": the store of a different campaign (its '" + kCampaignYamlAttribute +
             "' differs from the text of " + spec.sourcePath + "); accepted: " + accepted);
  // The same text can name packing files whose content changed: the store remembers their fingerprints.
  std::string fingerprints;
  readStringAttribute(file.get(), kPackingFingerprintsAttribute, fingerprints);
  if (fingerprints != packingFingerprints(spec))
    badInput(store + ": the packing files of campaign " + spec.sourcePath +
             " are not the ones the store was made from (their fingerprints differ); accepted: the same files, or "
             "another store (--output)");
  return StoreState::SameCampaign;
}

const char* toString(StoreState s) { return s == StoreState::Absent ? "absent" : "same campaign"; }

}  // namespace sgf
