// Files that appear whole or not at all: the content is built in memory,
// written to a temporary name beside the target with every write checked,
// flushed to disk, then renamed. A full disk or an unwritable directory gives
// a FileWriteError and leaves the old file (if any) untouched.
#pragma once

#include <H5Cpp.h>

#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>

namespace jamscale {

struct FileWriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void write_file_atomically(const std::string& path, const std::string& bytes);

// HDF5's C++ layer is not thread-safe: every HDF5 call in jamscale holds this.
std::mutex& h5_mutex();

// Builds an HDF5 file in memory (core driver) with body, then writes its
// image with write_file_atomically. Takes h5_mutex itself.
void write_h5_atomically(const std::string& path, const std::function<void(H5::H5File&)>& body);

}  // namespace jamscale
