#include "insitu/output_pattern.hpp"

#include <filesystem>

#include "util/error.hpp"
#include "util/parse.hpp"

namespace vki::insitu {

OutputPattern::OutputPattern(const std::string& pattern) {
  if (pattern.empty()) return;
  size_t at = 0;
  for (size_t open; (open = pattern.find('{', at)) != std::string::npos;) {
    const size_t close = pattern.find('}', open);
    VKI_REQUIRE(close != std::string::npos, UsageError,
                "'output' " << pattern << ": '{' without a closing '}'");
    const std::string field = pattern.substr(open + 1, close - open - 1);
    Piece piece{pattern.substr(at, open - at), 0};
    if (field != "step") {
      VKI_REQUIRE(field.rfind("step:0", 0) == 0 && field.size() > 6, UsageError,
                  "'output' " << pattern << ": unknown placeholder {" << field
                              << "} (expected {step} or {step:0N})");
      const uint64_t width = parse_u64(field.substr(6), "'output' {" + field + "}");
      VKI_REQUIRE(width >= 1 && width <= 20, UsageError,
                  "'output' " << pattern << ": the width of {" << field << "} must be 1..20");
      piece.width = static_cast<int>(width);
    }
    pieces_.push_back(piece);
    at = close + 1;
  }
  pieces_.push_back({pattern.substr(at), -1});

  namespace fs = std::filesystem;
  const fs::path first(path(0));
  VKI_REQUIRE(first.extension() == ".png", UsageError,
              "'output' " << pattern << ": the file name must end in .png");
  const fs::path dir = first.parent_path().empty() ? fs::path(".") : first.parent_path();
  std::error_code ec;
  VKI_REQUIRE(fs::is_directory(dir, ec), UsageError,
              "'output' " << pattern << ": directory " << dir.string() << " does not exist");
}

std::string OutputPattern::path(int64_t step) const {
  std::string out;
  for (const Piece& piece : pieces_) {
    out += piece.literal;
    if (piece.width < 0) continue;
    std::string digits = std::to_string(step);
    if (digits.size() < size_t(piece.width)) digits.insert(0, piece.width - digits.size(), '0');
    out += digits;
  }
  return out;
}

}  // namespace vki::insitu
