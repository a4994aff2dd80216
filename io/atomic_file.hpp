// All-or-nothing file output. The callback writes into a temporary file next to the target
// (path + ".tmp-<pid>", so the final rename stays within one file system and is atomic), which
// replaces the target only once everything has been written and closed without error. A reader
// therefore sees the old file or the complete new one, and a failed or interrupted write leaves
// no partial output behind. No fsync: this protects against our own failures, not power loss.
#pragma once

#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace vki {

class TemporaryFile;

// Several outputs that appear together or not at all: stage() writes each to its temporary file
// at once (so every write error surfaces before any target changes), commit() renames them all
// onto their targets. Whatever is not committed is removed, and existing targets stay untouched.
class StagedFiles {
 public:
  StagedFiles();
  ~StagedFiles();
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;

  // Errors as for write_file_atomically below.
  void stage(const std::string& path, const std::function<void(std::FILE*)>& write);
  void commit();

 private:
  std::vector<std::unique_ptr<TemporaryFile>> files_;
  std::vector<std::string> targets_;
};

// Throws UsageError naming path when the temporary file cannot be created (no such directory,
// no permission) or cannot be renamed onto path, and Error when writing or closing fails (disk
// full). The callback need not check its fwrite calls: the stream's error flag is checked after it
// returns. Anything the callback throws propagates after the temporary file has been removed.
void write_file_atomically(const std::string& path, const std::function<void(std::FILE*)>& write);

}  // namespace vki
