// Files that appear whole or not at all: the content is built in memory,
// written to a temporary name beside the target with every write checked,
// flushed to disk, then renamed. A full disk or an unwritable directory gives
// a FileWriteError and leaves the old file (if any) untouched.
#pragma once

#include <H5Cpp.h>

#include <cstdint>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>

namespace jamscale {

struct FileWriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A stale temporary of PATH (a dead writer's) is removed first.
void write_file_atomically(const std::string& path, const std::string& bytes);

// Temporaries (docs/data-format.md, "Temporary files"): every temporary
// jamscale writes is named PATH.tmp.PID.TAG, PID the writing process.
std::string temporary_name(const std::string& path, const std::string& tag);
// Removes the temporaries in FOLDER (not below) whose process is gone (not
// alive on this host, and older than a minute: another host's live writer is
// seconds old at most): a kill during a write leaves one behind. Names not of
// the form PATH.tmp.PID.TAG are left alone. Returns how many were removed.
std::size_t remove_stale_temporaries(const std::string& folder);

// A file that is not as jamscale wrote it: truncated, damaged on disk, or
// another program's. The message names the file and what is wrong.
struct FileIntegrityError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Integrity (docs/data-format.md, "Integrity"): each file jamscale writes
// carries a CRC-32 (zlib) over its bytes, checked before anything parses it,
// so that no damaged byte reaches HDF5 (whose parser can crash or hang on
// one) or a fit.
// - HDF5 files start with a 512-byte HDF5 user block, "jamscale-crc32 1 "
//   <8 hex digits> " " <bytes after the block> "\n", zero-padded; HDF5 and
//   h5py skip it.
// - CSV tables end with the line "# checksum: crc32 <8 hex digits>" over
//   every byte before it.
constexpr std::size_t kH5UserBlock = 512;
std::uint32_t crc32_of(const char* data, std::size_t n);

// Reads PATH whole, checks its checksum and opens the checked bytes in
// memory (read-only): HDF5 never reads the file itself. A file that starts
// with the bare HDF5 signature (written before checksums) opens as it is.
// Throws FileIntegrityError; the caller holds h5_mutex.
H5::H5File open_h5_checked(const std::string& path);
// Whether PATH starts as an HDF5 file, jamscale's (user block) or any other.
bool looks_like_h5(const std::string& path);

// TEXT with its checksum line appended; the check of such a text (a no-op
// where the text has no checksum line and REQUIRED is false).
std::string with_checksum_line(const std::string& text);
void check_checksum_line(const std::string& path, const std::string& text, bool required);

// HDF5's C++ layer is not thread-safe: every HDF5 call in jamscale holds this.
std::mutex& h5_mutex();

// Builds an HDF5 file in memory (core driver) with body, then writes its
// image, checksum block first, with write_file_atomically. Takes h5_mutex
// itself.
void write_h5_atomically(const std::string& path, const std::function<void(H5::H5File&)>& body);

}  // namespace jamscale
