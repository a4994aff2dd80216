// Write-to-temporary-then-rename output; see atomic_file.hpp.
#include "io/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "util/error.hpp"

namespace vki {

// Owns the temporary file until commit(): on every other way out, including exceptions from the
// callback, it closes and removes it. The methods return 0 or an errno value, captured at once
// because building the error message may clobber errno.
class TemporaryFile {
 public:
  explicit TemporaryFile(std::string path) : path_(std::move(path)) {}
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (file_ != nullptr) std::fclose(file_);
    if (opened_ && !committed_) std::remove(path_.c_str());
  }

  int open() {
    file_ = std::fopen(path_.c_str(), "wb");
    opened_ = file_ != nullptr;
    return opened_ ? 0 : errno;
  }
  std::FILE* file() const { return file_; }
  int close() {
    errno = 0;
    const bool written = std::fflush(file_) == 0 && std::ferror(file_) == 0;
    // A stream error flag from an earlier fwrite leaves errno unreliable; EIO is the honest guess.
    const int write_error = written ? 0 : (errno != 0 ? errno : EIO);
    const int close_error = std::fclose(file_) == 0 ? 0 : errno;
    file_ = nullptr;
    return write_error != 0 ? write_error : close_error;
  }
  int commit(const std::string& target) {
    committed_ = std::rename(path_.c_str(), target.c_str()) == 0;
    return committed_ ? 0 : errno;
  }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  bool opened_ = false;
  bool committed_ = false;
};

StagedFiles::StagedFiles() = default;
StagedFiles::~StagedFiles() = default;

void StagedFiles::stage(const std::string& path, const std::function<void(std::FILE*)>& write) {
  auto temporary = std::make_unique<TemporaryFile>(path + ".tmp-" + std::to_string(::getpid()));
  if (const int error = temporary->open()) {
    throw UsageError(path + ": cannot open for writing: " + std::strerror(error));
  }
  write(temporary->file());
  if (const int error = temporary->close()) {
    throw Error(path + ": write failed: " + std::strerror(error));
  }
  files_.push_back(std::move(temporary));
  targets_.push_back(path);
}

void StagedFiles::commit() {
  for (size_t i = 0; i < files_.size(); ++i) {
    if (const int error = files_[i]->commit(targets_[i])) {
      throw UsageError(targets_[i] + ": cannot replace the file: " + std::strerror(error));
    }
  }
}

void write_file_atomically(const std::string& path, const std::function<void(std::FILE*)>& write) {
  StagedFiles files;
  files.stage(path, write);
  files.commit();
}

}  // namespace vki
