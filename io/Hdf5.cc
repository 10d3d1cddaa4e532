#include "Hdf5.h"

#include <cstring>

namespace sgf::h5 {

void silenceLibrary() {
  static const bool once = [] {
    H5dont_atexit();  // must precede every other call; MPI_Finalize still closes the library
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)once;
}

std::string errorCause() {
  std::string cause;
  const auto innermost = [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
    if (e->desc && *e->desc) *static_cast<std::string*>(out) = e->desc;
    return 0;
  };
  // Downward walks from the API call to the origin: the last description seen is the cause.
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, innermost, &cause);
  for (char& c : cause)
    if (c == '\n' || c == '\r') c = ' ';
  return cause;
}

bool readStringAttribute(hid_t object, const char* name, std::string& out) {
  if (H5Aexists(object, name) <= 0) return false;
  const Id a = attribute(H5Aopen(object, name, H5P_DEFAULT));
  if (!a.ok()) return false;
  const Id t = type(H5Aget_type(a.get()));
  const Id s = space(H5Aget_space(a.get()));
  if (!t.ok() || !s.ok() || H5Tget_class(t.get()) != H5T_STRING) return false;
  if (H5Sget_simple_extent_npoints(s.get()) != 1) return false;
  const Id mem = type(H5Tcopy(H5T_C_S1));
  H5Tset_cset(mem.get(), H5Tget_cset(t.get()));  // HDF5 converts no string between character sets
  if (H5Tis_variable_str(t.get()) > 0) {
    H5Tset_size(mem.get(), H5T_VARIABLE);
    char* text = nullptr;
    if (H5Aread(a.get(), mem.get(), &text) < 0 || !text) return false;
    out = text;
    H5free_memory(text);
    return true;
  }
  const std::size_t size = H5Tget_size(t.get());
  if (size == 0) return false;
  std::vector<char> buf(size + 1, '\0');
  H5Tset_size(mem.get(), size);
  H5Tset_strpad(mem.get(), H5Tget_strpad(t.get()));
  if (H5Aread(a.get(), mem.get(), buf.data()) < 0) return false;
  out.assign(buf.data(), ::strnlen(buf.data(), size));
  return true;
}

bool readIntAttribute(hid_t object, const char* name, std::int64_t& out) {
  if (H5Aexists(object, name) <= 0) return false;
  const Id a = attribute(H5Aopen(object, name, H5P_DEFAULT));
  if (!a.ok()) return false;
  const Id t = type(H5Aget_type(a.get()));
  if (!t.ok() || H5Tget_class(t.get()) != H5T_INTEGER) return false;
  return H5Aread(a.get(), H5T_NATIVE_INT64, &out) >= 0;
}

std::vector<hsize_t> extent(hid_t dataset) {
  const Id s = space(check(H5Dget_space(dataset), "get a dataspace"));
  const int rank = H5Sget_simple_extent_ndims(s.get());
  if (rank < 0) throw Error(ErrorKind::Runtime, "HDF5: read a dataspace's rank");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(s.get(), dims.data(), nullptr);
  return dims;
}

}  // namespace sgf::h5
