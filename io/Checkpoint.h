#pragma once
// Task checkpoints (jobs/README.md, "Resume"): one file per running task, in a folder next
// to the store, `<store>.checkpoints/task-<index>.bin`, written atomically (a temporary file in the
// same folder, fsync, rename, fsync of the folder), so a kill at any moment leaves either the previous
// checkpoint or the new one, never a torn file. A header guards the payload (the task's own save()):
//   magic "SGFCKPT1", the campaign's fingerprint (a hash of its verbatim text), the task index, the
//   producer (sgf-mc version and git revision: a checkpoint only reloads bit-identically on the binary
//   that wrote it), the payload's size and its FNV-1a checksum.
#include <cstdint>
#include <functional>
#include <string>

namespace sgf {

struct CheckpointHeader {
  std::uint64_t campaign = 0;  // campaignFingerprint(spec.sourceText)
  std::uint64_t task = 0;      // the task's index
  std::string producer;        // "<version> <git revision>"
};

/// FNV-1a 64 of a text (the campaign's fingerprint in checkpoint headers).
std::uint64_t campaignFingerprint(const std::string& text);

/// `<store>.checkpoints`
std::string checkpointDirectory(const std::string& storePath);
/// `<store>.checkpoints/task-<index>.bin`
std::string checkpointPath(const std::string& storePath, std::size_t task);

/// Writes header + payload atomically at `path` (its folder must exist). Throws Error(Runtime) naming
/// the path on any failure, leaving the previous file, if any, untouched.
/// `midWrite` (tests) runs once half of the temporary file is written.
void writeCheckpoint(const std::string& path, const CheckpointHeader& header, const std::string& payload,
                     const std::function<void()>& midWrite = {});

struct CheckpointRead {
  bool found = false;    // a file exists at the path
  bool valid = false;    // and it is whole and belongs to the expected campaign, task and producer
  std::string problem;   // why not valid
  std::string payload;
};

/// Reads a checkpoint and checks it against `expected`. Never throws for a missing or bad file.
CheckpointRead readCheckpoint(const std::string& path, const CheckpointHeader& expected);

/// Removes a checkpoint if it exists (and the temporaries a killed writer may have left).
void removeCheckpoint(const std::string& path);

/// Creates the folder (one level) if it does not exist; throws Error(Runtime) naming it on failure.
void ensureDirectory(const std::string& dir);
/// Removes the folder if it is empty; true when it no longer exists.
bool removeDirectoryIfEmpty(const std::string& dir);

}  // namespace sgf
