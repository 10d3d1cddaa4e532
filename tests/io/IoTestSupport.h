#pragma once
// Shared helpers of the io tests: a fresh temporary folder, a snapshot of its files (to prove that
// nothing was created or changed), the sgf-mc binary run end to end, and HDF5 files that look like
// stores.
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

namespace sgf::test {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base && *base ? base : "/tmp") + "/sgf-io-XXXXXX";
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const fs::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

 private:
  fs::path path_;
};

/// Every file under a folder with its size and contents: equal snapshots mean nothing was created,
/// removed or changed.
inline std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (e.is_regular_file()) {
      std::ifstream in(e.path(), std::ios::binary);
      std::ostringstream s;
      s << in.rdbuf();
      files[rel] = s.str();
    } else {
      files[rel] = e.is_directory() ? "<dir>" : "<special>";
    }
  }
  return files;
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct RunResult {
  int code = -1;
  std::string out, err;
};

inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Runs `prefix BINARY args` in `cwd` through the shell, capturing stdout and stderr into files
/// beside the folder (so they are not part of its snapshot).
inline RunResult run(const fs::path& cwd, const std::string& args, const std::string& prefix = "") {
  const std::string capture = cwd.string() + ".capture";
  const std::string cmd = "cd " + quote(cwd.string()) + " && " + prefix + " " + quote(SGF_MC_BINARY) + " " + args +
                          " > " + quote(capture + ".out") + " 2> " + quote(capture + ".err") + " < /dev/null";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readText(capture + ".out");
  r.err = readText(capture + ".err");
  std::error_code ec;
  fs::remove(capture + ".out", ec);
  fs::remove(capture + ".err", ec);
  return r;
}

/// An HDF5 file with, optionally, a root string attribute campaign_yaml (fixed or variable length).
inline void writeStore(const std::string& path, const std::string* campaignYaml, bool variableLength = false) {
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("H5Fcreate failed: " + path);
  if (campaignYaml) {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, variableLength ? H5T_VARIABLE : campaignYaml->size() + 1);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(f, "campaign_yaml", type, space, H5P_DEFAULT, H5P_DEFAULT);
    if (variableLength) {
      const char* p = campaignYaml->c_str();
      H5Awrite(a, type, &p);
    } else {
      H5Awrite(a, type, campaignYaml->c_str());
    }
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
  }
  H5Fclose(f);
}

}  // namespace sgf::test
