// .npy reading and writing; see npy.hpp. The format is specified in numpy's
// numpy/lib/format.py: magic "\x93NUMPY", major and minor version bytes, a little-endian header
// length (2 bytes in version 1.0, 4 bytes in 2.0 and 3.0), then a Python dict literal padded with
// spaces and ended by '\n', then the raw array data.
#include "io/npy.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/reserve_particles.hpp"
#include "io/text_fields.hpp"
#include "util/error.hpp"

namespace vki {

namespace {

static_assert(std::endian::native == std::endian::little,
              "the .npy code copies little-endian data without byte swapping");

constexpr std::string_view kMagic("\x93NUMPY", 6);

struct Header {
  std::string descr;
  bool fortran_order = false;
  std::vector<std::uint64_t> shape;
};

std::string shape_text(const std::vector<std::uint64_t>& shape) {
  std::ostringstream text;
  text << '(';
  for (std::size_t i = 0; i < shape.size(); ++i) text << (i ? ", " : "") << shape[i];
  text << (shape.size() == 1 ? ",)" : ")");
  return text.str();
}

// Parses the one kind of Python literal a .npy header holds: a dict with a 'descr' string,
// 'fortran_order' True or False, and 'shape' a tuple of integers.
class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& path) : text_(text), path_(path) {}

  Header parse() {
    Header header;
    bool seen[3] = {false, false, false};
    expect('{');
    while (!accept('}')) {
      const std::string key = string_literal();
      expect(':');
      if (key == "descr") {
        VKI_REQUIRE(
            !accept('['), UsageError,
            path_ << ": unsupported dtype: a structured dtype (list of fields); " << kAccepted);
        header.descr = string_literal();
        seen[0] = true;
      } else if (key == "fortran_order") {
        header.fortran_order = boolean();
        seen[1] = true;
      } else if (key == "shape") {
        header.shape = integer_tuple();
        seen[2] = true;
      } else {
        fail("unexpected key '" + key + "'");
      }
      if (!accept(',')) {
        expect('}');
        break;
      }
    }
    if (!seen[0] || !seen[1] || !seen[2]) fail("it needs 'descr', 'fortran_order' and 'shape'");
    return header;
  }

  static constexpr std::string_view kAccepted =
      "accepted: '<f4' (float32) and '<f8' (float64), little-endian";

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw UsageError(path_ + ": malformed .npy header: " + problem + " (at byte " +
                     std::to_string(pos_) + " of \"" + std::string(text_) + "\")");
  }

  void skip_blanks() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\n')) ++pos_;
  }

  bool accept(char c) {
    skip_blanks();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }

  void expect(char c) {
    if (!accept(c)) fail(std::string("expected '") + c + "'");
  }

  std::string string_literal() {
    skip_blanks();
    const char quote = pos_ < text_.size() ? text_[pos_] : '\0';
    if (quote != '\'' && quote != '"') fail("expected a quoted string");
    const std::size_t end = text_.find(quote, pos_ + 1);
    if (end == std::string_view::npos) fail("unterminated string");
    const std::string value(text_.substr(pos_ + 1, end - pos_ - 1));
    pos_ = end + 1;
    return value;
  }

  bool boolean() {
    skip_blanks();
    for (const bool value : {true, false}) {
      const std::string_view word = value ? "True" : "False";
      if (text_.substr(pos_, word.size()) == word) {
        pos_ += word.size();
        return value;
      }
    }
    fail("expected True or False");
  }

  std::vector<std::uint64_t> integer_tuple() {
    std::vector<std::uint64_t> values;
    expect('(');
    while (!accept(')')) {
      skip_blanks();
      const std::size_t start = pos_;
      while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') ++pos_;
      const auto value = parse_uint(text_.substr(start, pos_ - start));
      if (!value) fail("expected a non-negative integer");
      values.push_back(*value);
      accept('L');  // Python 2 numpy wrote longs as "3L"
      if (!accept(',')) {
        expect(')');
        break;
      }
    }
    return values;
  }

  std::string_view text_;
  const std::string& path_;
  std::size_t pos_ = 0;
};

// Reads little-endian unsigned integer fields of the prefix.
std::uint32_t little_endian(const unsigned char* bytes, int count) {
  std::uint32_t value = 0;
  for (int i = count - 1; i >= 0; --i) value = value << 8 | bytes[i];
  return value;
}

// Widens rows of T (float or double) into spheres, a chunk at a time so that no second copy of a
// large file is ever held in memory.
template <class T>
void read_rows(std::ifstream& in, std::uint64_t rows, std::size_t cols, const std::string& path,
               Particles& out) {
  constexpr std::uint64_t kChunkRows = 1 << 16;
  std::vector<T> chunk(std::min(rows, kChunkRows) * cols);
  reserve_particles(out, rows, cols == 5, path);
  for (std::uint64_t done = 0; done < rows;) {
    const std::size_t n = std::min(rows - done, kChunkRows);
    in.read(reinterpret_cast<char*>(chunk.data()),
            static_cast<std::streamsize>(n * cols * sizeof(T)));
    VKI_REQUIRE(in, UsageError, path << ": read error in the data: " << std::strerror(errno));
    for (std::size_t i = 0; i < n; ++i) {
      const T* row = &chunk[i * cols];
      out.spheres.push_back({row[0], row[1], row[2], row[3]});
      if (cols == 5) out.scalar.push_back(row[4]);
    }
    done += n;
  }
}

void write_npy(StagedFiles& files, const std::string& path, std::string_view descr,
               const void* data, std::size_t item_size, std::size_t rows, std::size_t cols) {
  std::string header = "{'descr': '" + std::string(descr) +
                       "', 'fortran_order': False, 'shape': (" + std::to_string(rows) + ", " +
                       std::to_string(cols) + "), }";
  // Like numpy: room for the row count to grow to 21 digits so the header can be rewritten in
  // place when rows are appended, then padding so the data starts on a 64-byte boundary.
  header.append(21 - std::to_string(rows).size(), ' ');
  const std::size_t prefix_size = kMagic.size() + 4;
  header.append(64 - (prefix_size + header.size() + 1) % 64, ' ');
  header += '\n';
  const auto length = static_cast<std::uint16_t>(header.size());
  const unsigned char prefix_tail[4] = {1, 0, static_cast<unsigned char>(length & 0xff),
                                        static_cast<unsigned char>(length >> 8)};
  files.stage(path, [&](std::FILE* file) {
    std::fwrite(kMagic.data(), 1, kMagic.size(), file);
    std::fwrite(prefix_tail, 1, sizeof prefix_tail, file);
    std::fwrite(header.data(), 1, header.size(), file);
    if (rows * cols != 0) std::fwrite(data, item_size, rows * cols, file);
  });
}

}  // namespace

Particles read_npy_particles(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  VKI_REQUIRE(in.is_open(), UsageError, path << ": cannot open: " << std::strerror(errno));
  const std::streamoff end = in.tellg();
  VKI_REQUIRE(end >= 0, UsageError, path << ": cannot find the file size (not a regular file?)");
  const auto file_size = static_cast<std::uint64_t>(end);
  in.seekg(0);

  unsigned char prefix[12] = {};
  in.read(reinterpret_cast<char*>(prefix), kMagic.size());
  VKI_REQUIRE(in && std::memcmp(prefix, kMagic.data(), kMagic.size()) == 0, UsageError,
              path << ": not a .npy file (bad magic; expected \"\\x93NUMPY\")");
  in.read(reinterpret_cast<char*>(prefix + 6), 2);
  VKI_REQUIRE(in, UsageError, path << ": truncated header: the file ends in the version");
  const int major = prefix[6], minor = prefix[7];
  VKI_REQUIRE(major >= 1 && major <= 3 && minor == 0, UsageError,
              path << ": unsupported .npy version " << major << "." << minor
                   << " (accepted: 1.0, 2.0, 3.0)");
  const int length_size = major == 1 ? 2 : 4;
  in.read(reinterpret_cast<char*>(prefix + 8), length_size);
  VKI_REQUIRE(in, UsageError, path << ": truncated header: the file ends in the header length");
  const std::uint64_t header_size = little_endian(prefix + 8, length_size);
  const std::uint64_t data_offset = 8 + length_size + header_size;
  VKI_REQUIRE(data_offset <= file_size, UsageError,
              path << ": truncated header: it says " << header_size << " bytes, the file has "
                   << file_size - (8 + length_size) << " after the header length");
  std::string text(header_size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(header_size));
  VKI_REQUIRE(in, UsageError, path << ": read error in the header: " << std::strerror(errno));
  const Header header = HeaderParser(text, path).parse();

  VKI_REQUIRE(header.descr == "<f4" || header.descr == "<f8", UsageError,
              path << ": unsupported dtype '" << header.descr << "'; " << HeaderParser::kAccepted);
  VKI_REQUIRE(!header.fortran_order, UsageError,
              path << ": fortran_order is True; only C-order arrays are supported"
                   << " (save numpy.ascontiguousarray(a))");
  VKI_REQUIRE(header.shape.size() == 2 && (header.shape[1] == 4 || header.shape[1] == 5),
              UsageError,
              path << ": wrong shape " << shape_text(header.shape)
                   << "; expected (N, 4) rows of x y z radius, or (N, 5) with a scalar last");

  const bool is_f32 = header.descr == "<f4";
  const std::uint64_t rows = header.shape[0];
  const std::size_t cols = header.shape[1];
  const std::uint64_t row_size = cols * (is_f32 ? 4 : 8);
  // Comparing rows against the available rows cannot overflow, unlike rows * row_size.
  VKI_REQUIRE(rows <= (file_size - data_offset) / row_size, UsageError,
              path << ": file is truncated: shape " << shape_text(header.shape) << " needs " << rows
                   << " rows of " << row_size << " bytes, but only " << file_size - data_offset
                   << " bytes of data are present");

  Particles particles;
  particles.source = path;
  particles.input_was_float32 = is_f32;
  if (is_f32) {
    read_rows<float>(in, rows, cols, path, particles);
  } else {
    read_rows<double>(in, rows, cols, path, particles);
  }
  return particles;
}

void write_npy_f32(StagedFiles& files, const std::string& path, const float* data, std::size_t rows,
                   std::size_t cols) {
  write_npy(files, path, "<f4", data, sizeof(float), rows, cols);
}

void write_npy_i64(StagedFiles& files, const std::string& path, const std::int64_t* data,
                   std::size_t rows, std::size_t cols) {
  write_npy(files, path, "<i8", data, sizeof(std::int64_t), rows, cols);
}

void write_npy_f32(const std::string& path, const float* data, std::size_t rows, std::size_t cols) {
  StagedFiles files;
  write_npy_f32(files, path, data, rows, cols);
  files.commit();
}

void write_npy_i64(const std::string& path, const std::int64_t* data, std::size_t rows,
                   std::size_t cols) {
  StagedFiles files;
  write_npy_i64(files, path, data, rows, cols);
  files.commit();
}

}  // namespace vki
