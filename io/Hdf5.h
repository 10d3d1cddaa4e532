#pragma once
// A thin RAII layer over the HDF5 C API (HighFive is not packaged in Debian 12): owning handles,
// error checks that throw sgf::Error(Runtime) naming the object, fixed-length string types and
// scalar attributes. Used by the store, its /analysis group and the store check; nothing here knows
// the store's schema.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "Error.h"

namespace sgf::h5 {

/// An owning hid_t with its close function; move-only.
class Id {
 public:
  Id() = default;
  Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Id() { reset(); }
  Id(Id&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
  Id& operator=(Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      close_ = o.close_;
    }
    return *this;
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;

  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }
  /// Closes now; false (and nothing thrown) when the close call reports an error.
  bool reset() {
    bool fine = true;
    if (id_ >= 0 && close_) fine = close_(id_) >= 0;
    id_ = H5I_INVALID_HID;
    return fine;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

inline Id file(hid_t id) { return {id, H5Fclose}; }
inline Id group(hid_t id) { return {id, H5Gclose}; }
inline Id dataset(hid_t id) { return {id, H5Dclose}; }
inline Id space(hid_t id) { return {id, H5Sclose}; }
inline Id type(hid_t id) { return {id, H5Tclose}; }
inline Id plist(hid_t id) { return {id, H5Pclose}; }
inline Id attribute(hid_t id) { return {id, H5Aclose}; }

/// The innermost message of HDF5's current error stack ("" when empty): the cause, e.g. "incorrect
/// metadata checksum after all read attempts", in one line.
std::string errorCause();

/// Throws Error(Runtime) "HDF5: <what>[: <cause>]" when an id or a status is negative.
inline hid_t check(hid_t id, const std::string& what) {
  if (id < 0) {
    const std::string cause = errorCause();
    throw Error(ErrorKind::Runtime, "HDF5: " + what + (cause.empty() ? "" : ": " + cause));
  }
  return id;
}
inline void checkStatus(herr_t status, const std::string& what) { check(status < 0 ? -1 : 0, what); }

/// Once per process, before the library's first use: HDF5 prints its error stack for every failing
/// call, and at exit it prints "infinite loop closing library" with a line of its internal state when
/// a damaged file left objects it cannot close. sgf-mc reports every failure itself in one line, and
/// closes every file it opens (RAII), so neither print is needed.
void silenceLibrary();

/// Silences HDF5's error stack printing while alive (our own messages say what failed).
class Quiet {
 public:
  Quiet() {
    silenceLibrary();
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~Quiet() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  Quiet(const Quiet&) = delete;
  Quiet& operator=(const Quiet&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

/// A fixed-length, NUL-padded string type of `size` bytes (size >= 1). The character set is ASCII:
/// HDF5 converts no string between character sets, and io/CampaignStoreCheck reads campaign_yaml as
/// ASCII (the bytes themselves may be UTF-8; h5py returns fixed-length strings as bytes either way).
inline Id fixedString(std::size_t size) {
  Id t = type(check(H5Tcopy(H5T_C_S1), "copy the string type"));
  checkStatus(H5Tset_size(t.get(), size < 1 ? 1 : size), "set a string size");
  checkStatus(H5Tset_strpad(t.get(), H5T_STR_NULLPAD), "set a string padding");
  checkStatus(H5Tset_cset(t.get(), H5T_CSET_ASCII), "set a string character set");
  return t;
}

/// Writes a scalar attribute (created here; the object must not have it yet).
/// The text is stored NUL-terminated in value.size() + 1 bytes (as io/CampaignStoreCheck reads it).
inline void writeStringAttribute(hid_t object, const char* name, const std::string& value) {
  const Id t = fixedString(value.size() + 1);
  checkStatus(H5Tset_strpad(t.get(), H5T_STR_NULLTERM), "set a string padding");
  const Id s = space(check(H5Screate(H5S_SCALAR), "create a scalar dataspace"));
  const Id a = attribute(check(H5Acreate2(object, name, t.get(), s.get(), H5P_DEFAULT, H5P_DEFAULT),
                               std::string("create attribute ") + name));
  checkStatus(H5Awrite(a.get(), t.get(), value.c_str()), std::string("write attribute ") + name);
}

template <class T>
inline void writeScalarAttribute(hid_t object, const char* name, hid_t fileType, hid_t memType, const T& value) {
  const Id s = space(check(H5Screate(H5S_SCALAR), "create a scalar dataspace"));
  const Id a = attribute(check(H5Acreate2(object, name, fileType, s.get(), H5P_DEFAULT, H5P_DEFAULT),
                               std::string("create attribute ") + name));
  checkStatus(H5Awrite(a.get(), memType, &value), std::string("write attribute ") + name);
}

/// Reads a scalar string attribute (fixed or variable length); false when absent or of another kind.
bool readStringAttribute(hid_t object, const char* name, std::string& out);
/// Reads a scalar integer attribute; false when absent or not an integer.
bool readIntAttribute(hid_t object, const char* name, std::int64_t& out);

/// The dimensions of a dataset's simple dataspace.
std::vector<hsize_t> extent(hid_t dataset);

}  // namespace sgf::h5
