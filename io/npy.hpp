// NumPy .npy files: the particle reader and two small array writers. The reader takes format
// versions 1.0, 2.0 and 3.0, little-endian float32 ('<f4') or float64 ('<f8'), C order, shape
// (N, 4) holding x y z radius per row or (N, 5) with a scalar last; N may be 0. The writers emit
// version 1.0 with the header padded to a multiple of 64 bytes, as numpy itself does, so numpy
// and other readers can map the data aligned.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "io/atomic_file.hpp"
#include "io/particles.hpp"

namespace vki {

// Throws UsageError, with a message that starts with the path, for a file that is missing or
// unreadable, lacks the magic, has a truncated or malformed header, an unsupported dtype,
// fortran_order True, a shape other than (N, 4) or (N, 5), or less data than the shape needs.
Particles read_npy_particles(const std::string& path);

// Write a C-order 2-D array of rows x cols values through write_file_atomically. data may be
// null when rows * cols is 0.
void write_npy_f32(const std::string& path, const float* data, std::size_t rows, std::size_t cols);
void write_npy_i64(const std::string& path, const std::int64_t* data, std::size_t rows,
                   std::size_t cols);
// The same, staged into `files` to appear together with other outputs on files.commit().
void write_npy_f32(StagedFiles& files, const std::string& path, const float* data, std::size_t rows,
                   std::size_t cols);
void write_npy_i64(StagedFiles& files, const std::string& path, const std::int64_t* data,
                   std::size_t rows, std::size_t cols);

}  // namespace vki
