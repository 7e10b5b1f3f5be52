#include "atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>
#include <thread>
#include <vector>

namespace jamscale {

std::mutex& h5_mutex() {
  static std::mutex m;
  return m;
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
  std::ostringstream name;
  name << path << ".tmp." << getpid() << "." << std::hash<std::thread::id>{}(std::this_thread::get_id());
  const std::string tmp = name.str();
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw FileWriteError(path + ": cannot write (" + std::strerror(errno) + ")");
  std::size_t done = 0;
  int err = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    done += static_cast<std::size_t>(w);
  }
  if (!err && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && !err) err = errno;
  if (!err && ::rename(tmp.c_str(), path.c_str()) != 0) err = errno;
  if (err) {
    ::unlink(tmp.c_str());
    throw FileWriteError(path + ": cannot write (" + std::strerror(err) + "; disk full or directory not writable?)");
  }
}

void write_h5_atomically(const std::string& path, const std::function<void(H5::H5File&)>& body) {
  std::vector<char> image;
  {
    std::lock_guard<std::mutex> lock(h5_mutex());
    try {
      H5::Exception::dontPrint();
      H5::FileAccPropList fapl;
      fapl.setCore(1 << 20, false);  // in memory only
      H5::H5File file(path + ".in-memory", H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, fapl);
      body(file);
      file.flush(H5F_SCOPE_GLOBAL);
      const ssize_t n = H5Fget_file_image(file.getId(), nullptr, 0);
      if (n <= 0) throw FileWriteError(path + ": HDF5 could not build the file image");
      image.resize(static_cast<std::size_t>(n));
      H5Fget_file_image(file.getId(), image.data(), image.size());
      file.close();
    } catch (const H5::Exception& e) {
      throw FileWriteError(path + ": HDF5 error while building the file (" + e.getDetailMsg() + ")");
    }
  }
  write_file_atomically(path, std::string(image.begin(), image.end()));
}

}  // namespace jamscale
