// The output file name of each rendered step: a pattern in which "{step}" is replaced by the
// step number and "{step:0N}" by the step zero-padded to N digits (1 <= N <= 20), e.g.
// "out/frame_{step:06}.png". Empty means no file. Any other "{...}" is an error, so a typo is
// not silently written into every file name.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vki::insitu {

class OutputPattern {
 public:
  OutputPattern() = default;
  // Throws UsageError naming 'output' for a bad placeholder, a name not ending in .png, or a
  // directory (of the path for step 0) that does not exist.
  explicit OutputPattern(const std::string& pattern);

  bool empty() const { return pieces_.empty(); }
  std::string path(int64_t step) const;

 private:
  struct Piece {
    std::string literal;  // text before the placeholder
    int width = -1;       // the step's zero-padded width; -1: no placeholder (the tail)
  };
  std::vector<Piece> pieces_;
};

}  // namespace vki::insitu
