#include "Checkpoint.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "Error.h"

namespace sgf {

namespace {

constexpr char kMagic[8] = {'S', 'G', 'F', 'C', 'K', 'P', 'T', '1'};

std::uint64_t fnv1a(const char* data, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ull) {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001b3ull;
  }
  return h;
}

void putU64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

bool getU64(const std::string& in, std::size_t& at, std::uint64_t& v) {
  if (at + 8 > in.size()) return false;
  v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[at + i])) << (8 * i);
  at += 8;
  return true;
}

[[noreturn]] void fail(const std::string& what, const std::string& path) {
  throw Error(ErrorKind::Runtime, "checkpoint " + path + ": " + what + ": " + std::strerror(errno));
}

std::string parentOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

void writeAll(int fd, const std::string& data, const std::string& path) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write failed", path);
    }
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

std::uint64_t campaignFingerprint(const std::string& text) { return fnv1a(text.data(), text.size()); }

std::string checkpointDirectory(const std::string& storePath) { return storePath + ".checkpoints"; }

std::string checkpointPath(const std::string& storePath, std::size_t task) {
  return checkpointDirectory(storePath) + "/task-" + std::to_string(task) + ".bin";
}

void writeCheckpoint(const std::string& path, const CheckpointHeader& header, const std::string& payload,
                     const std::function<void()>& midWrite) {
  std::string data(kMagic, sizeof kMagic);
  putU64(data, header.campaign);
  putU64(data, header.task);
  putU64(data, header.producer.size());
  data += header.producer;
  putU64(data, payload.size());
  putU64(data, fnv1a(payload.data(), payload.size()));
  data += payload;

  const std::string temp = path + ".tmp-" + std::to_string(::getpid());
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create " + temp, path);
  try {
    if (midWrite) {
      writeAll(fd, data.substr(0, data.size() / 2), temp);
      midWrite();
      writeAll(fd, data.substr(data.size() / 2), temp);
    } else {
      writeAll(fd, data, temp);
    }
    if (::fsync(fd) != 0) fail("fsync failed", temp);
  } catch (...) {
    ::close(fd);
    ::unlink(temp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    ::unlink(temp.c_str());
    fail("close failed", temp);
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    ::unlink(temp.c_str());
    fail("rename failed", path);
  }
  // The rename itself must survive a crash: sync the folder.
  const int dir = ::open(parentOf(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

CheckpointRead readCheckpoint(const std::string& path, const CheckpointHeader& expected) {
  CheckpointRead r;
  std::ifstream in(path, std::ios::binary);
  if (!in) return r;
  r.found = true;
  std::ostringstream s;
  s << in.rdbuf();
  const std::string data = s.str();
  std::size_t at = sizeof kMagic;
  std::uint64_t campaign = 0, task = 0, producerSize = 0, size = 0, sum = 0;
  if (data.size() < sizeof kMagic || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0) {
    r.problem = "not an sgf-mc checkpoint";
    return r;
  }
  if (!getU64(data, at, campaign) || !getU64(data, at, task) || !getU64(data, at, producerSize) ||
      at + producerSize > data.size()) {
    r.problem = "truncated header";
    return r;
  }
  const std::string producer = data.substr(at, producerSize);
  at += producerSize;
  if (!getU64(data, at, size) || !getU64(data, at, sum) || at + size != data.size()) {
    r.problem = "truncated payload";
    return r;
  }
  if (campaign != expected.campaign) {
    r.problem = "written for another campaign";
    return r;
  }
  if (task != expected.task) {
    r.problem = "written for task " + std::to_string(task);
    return r;
  }
  if (producer != expected.producer) {
    r.problem = "written by sgf-mc " + producer + " (this is " + expected.producer + ")";
    return r;
  }
  if (fnv1a(data.data() + at, size) != sum) {
    r.problem = "checksum mismatch";
    return r;
  }
  r.payload = data.substr(at);
  r.valid = true;
  return r;
}

void removeCheckpoint(const std::string& path) {
  ::unlink(path.c_str());
  // Temporaries of this process (a kill of an earlier one may leave its own: ensureDirectory's caller
  // sweeps those when the campaign ends).
  ::unlink((path + ".tmp-" + std::to_string(::getpid())).c_str());
}

void ensureDirectory(const std::string& dir) {
  if (::mkdir(dir.c_str(), 0755) == 0) return;
  if (errno == EEXIST) {
    struct stat st {};
    if (::stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return;
    errno = ENOTDIR;
  }
  throw Error(ErrorKind::Runtime, "cannot create the checkpoint folder " + dir + ": " + std::strerror(errno));
}

bool removeDirectoryIfEmpty(const std::string& dir) {
  // Stale temporaries of killed writers go first.
  if (DIR* d = ::opendir(dir.c_str())) {
    std::vector<std::string> stale;
    while (const dirent* e = ::readdir(d)) {
      const std::string name = e->d_name;
      if (name.find(".tmp-") != std::string::npos) stale.push_back(dir + "/" + name);
    }
    ::closedir(d);
    for (const std::string& f : stale) ::unlink(f.c_str());
  }
  if (::rmdir(dir.c_str()) == 0) return true;
  return errno == ENOENT;
}

}  // namespace sgf
