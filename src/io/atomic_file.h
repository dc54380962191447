// Writing output files so that a reader never sees half of one: the content
// goes to a temporary file in the same directory, is flushed, and is renamed
// over the destination (rename is atomic within a file system).
//
// Usage:
//   EnsureDirectory(out_dir);                                   // throws OutputError
//   WriteFileAtomically(out_dir / "results.csv", csv_text);     // all or nothing
#ifndef JCSWEEP_IO_ATOMIC_FILE_H_
#define JCSWEEP_IO_ATOMIC_FILE_H_

#include <filesystem>
#include <span>
#include <stdexcept>
#include <string_view>

#include "core/errors.h"

namespace jcsweep::io {

class OutputError : public RunFailure {
 public:
  using RunFailure::RunFailure;
};

// Throws OutputError naming the path and the system's reason on failure, and
// leaves no temporary file behind.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);
void WriteFileAtomically(const std::filesystem::path& path, std::span<const unsigned char> content);

// Creates the directory and its parents; throws OutputError when that fails
// or when the path exists and is not a directory.
void EnsureDirectory(const std::filesystem::path& dir);

}  // namespace jcsweep::io

#endif  // JCSWEEP_IO_ATOMIC_FILE_H_
