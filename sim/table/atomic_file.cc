#include "atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <zlib.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>
#include <vector>

namespace jamscale {

std::mutex& h5_mutex() {
  static std::mutex m;
  return m;
}

std::string temporary_name(const std::string& path, const std::string& tag) {
  return path + ".tmp." + std::to_string(::getpid()) + "." + tag;
}

namespace {

// The stale temporaries in FOLDER whose names start with PREFIX (all: ""):
// named NAME.tmp.PID.TAG (TAG without dots), PID not a live process of this
// host, and older than a minute. The age keeps another host's live writer's
// temporary (shards on a shared file system; a write takes well under a
// second), whose PID means nothing here. A name not of that form is not ours.
std::size_t remove_stale(const std::string& folder, const std::string& prefix) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::path> stale;
  const auto minute_ago = fs::file_time_type::clock::now() - std::chrono::minutes(1);
  for (const auto& e : fs::directory_iterator(folder.empty() ? "." : folder, ec)) {
    const std::string name = e.path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const auto at = name.rfind(".tmp.");
    if (at == std::string::npos || at + 5 < prefix.size()) continue;
    const char* digits = name.c_str() + at + 5;
    char* end = nullptr;
    const long pid = std::strtol(digits, &end, 10);
    if (end == digits || *end != '.' || pid <= 0 || std::strchr(end + 1, '.') != nullptr) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM) continue;  // alive
    std::error_code age_ec;
    const auto written = fs::last_write_time(e.path(), age_ec);
    if (age_ec || written > minute_ago) continue;
    stale.push_back(e.path());
  }
  std::size_t removed = 0;
  for (const auto& f : stale) removed += fs::remove(f, ec) ? 1 : 0;
  return removed;
}

}  // namespace

std::size_t remove_stale_temporaries(const std::string& folder) { return remove_stale(folder, ""); }

void write_file_atomically(const std::string& path, const std::string& bytes) {
  // A kill during an earlier write of this file left its temporary: gone with this write.
  const std::filesystem::path target(path);
  remove_stale(target.parent_path().string(), target.filename().string() + ".tmp.");
  std::ostringstream tag;
  tag << std::hash<std::thread::id>{}(std::this_thread::get_id());
  const std::string tmp = temporary_name(path, tag.str());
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

namespace {

const char kH5Signature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
const char kBlockMagic[] = "jamscale-crc32 1 ";
const char kLineMagic[] = "# checksum: crc32 ";

std::string read_whole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileIntegrityError(path + ": cannot read the file (" + std::strerror(errno) + ")");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw FileIntegrityError(path + ": read error (" + std::strerror(errno) + ")");
  return bytes;
}

std::string hex8(std::uint32_t x) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%08x", x);
  return buf;
}

// The user block: "jamscale-crc32 1 <crc> <bytes after the block>\n", zero-padded.
std::string h5_block(std::uint32_t crc, unsigned long long size) {
  std::string block = kBlockMagic + hex8(crc) + " " + std::to_string(size) + "\n";
  block.resize(kH5UserBlock, '\0');
  return block;
}

}  // namespace

std::uint32_t crc32_of(const char* data, std::size_t n) {
  return static_cast<std::uint32_t>(crc32_z(crc32_z(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(data), n));
}

bool looks_like_h5(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[sizeof kBlockMagic - 1] = {0};
  in.read(head, sizeof head);
  const auto got = static_cast<std::size_t>(in.gcount());
  return (got >= 8 && std::memcmp(head, kH5Signature, 8) == 0) ||
         (got == sizeof head && std::memcmp(head, kBlockMagic, sizeof head) == 0);
}

H5::H5File open_h5_checked(const std::string& path) {
  const std::string bytes = read_whole(path);
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kH5Signature, 8) == 0)
    return H5::H5File(path, H5F_ACC_RDONLY);  // written before checksums: as it is
  const std::size_t m = sizeof kBlockMagic - 1;
  if (bytes.size() < kH5UserBlock || bytes.compare(0, m, kBlockMagic) != 0)
    throw FileIntegrityError(path + ": not a jamscale HDF5 file, or its first bytes are damaged");
  unsigned crc = 0;
  unsigned long long size = 0;
  char tail = 0;
  if (std::sscanf(bytes.c_str() + m, "%8x %llu%c", &crc, &size, &tail) != 3 || tail != '\n' ||
      bytes.compare(0, kH5UserBlock, h5_block(crc, size)) != 0)  // byte for byte: 'A' reads as 'a' in hex
    throw FileIntegrityError(path + ": damaged checksum block");
  if (size != bytes.size() - kH5UserBlock)
    throw FileIntegrityError(path + ": " + std::to_string(bytes.size()) + " bytes, written with " +
                             std::to_string(size + kH5UserBlock) + " (truncated or damaged)");
  const std::uint32_t got = crc32_of(bytes.data() + kH5UserBlock, size);
  if (got != crc)
    throw FileIntegrityError(path + ": damaged (checksum " + hex8(got) + ", written " + hex8(crc) + ")");
  H5::FileAccPropList fapl;
  fapl.setCore(bytes.size(), false);
  if (H5Pset_file_image(fapl.getId(), const_cast<char*>(bytes.data()), bytes.size()) < 0)
    throw FileIntegrityError(path + ": HDF5 could not take the file's image");
  // The name only labels the image, and must not be an existing file: HDF5
  // refuses to open an image under the name of a file on disk.
  return H5::H5File("/nonexistent-jamscale-image" + path, H5F_ACC_RDONLY, H5::FileCreatPropList::DEFAULT, fapl);
}

std::string with_checksum_line(const std::string& text) {
  return text + kLineMagic + hex8(crc32_of(text.data(), text.size())) + "\n";
}

void check_checksum_line(const std::string& path, const std::string& text, bool required) {
  std::size_t end = text.size();
  while (end > 0 && (text[end - 1] == '\n' || text[end - 1] == '\r')) --end;
  const std::size_t start = text.rfind('\n', end == 0 ? 0 : end - 1);
  const std::size_t line = start == std::string::npos ? 0 : start + 1;
  const std::size_t m = sizeof kLineMagic - 1;
  if (text.compare(line, m, kLineMagic) != 0) {
    if (required) throw FileIntegrityError(path + ": no checksum line at its end (truncated or damaged)");
    return;
  }
  // The last line, 8 hex digits and one '\n': nothing after it that the checksum does not cover, and the digits
  // byte for byte as written ('A' reads as 'a' in hex).
  unsigned crc = 0;
  if (line + m + 9 != text.size() || text.back() != '\n' || std::sscanf(text.c_str() + line + m, "%8x", &crc) != 1 ||
      text.compare(line + m, 8, hex8(crc)) != 0)
    throw FileIntegrityError(path + ": damaged checksum line");
  const std::uint32_t got = crc32_of(text.data(), line);
  if (got != crc) throw FileIntegrityError(path + ": damaged (checksum " + hex8(got) + ", written " + hex8(crc) + ")");
}

void write_h5_atomically(const std::string& path, const std::function<void(H5::H5File&)>& body) {
  std::vector<char> image;
  {
    std::lock_guard<std::mutex> lock(h5_mutex());
    try {
      H5::Exception::dontPrint();
      H5::FileAccPropList fapl;
      fapl.setCore(1 << 20, false);  // in memory only
      H5::FileCreatPropList fcpl;
      fcpl.setUserblock(kH5UserBlock);  // the checksum block, filled in below
      H5::H5File file(path + ".in-memory", H5F_ACC_TRUNC, fcpl, fapl);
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
  // HDF5's image is the file after its user block (its addresses count from
  // the block's end): the block goes in front.
  if (image.size() < 8 || std::memcmp(image.data(), kH5Signature, 8) != 0)
    throw FileWriteError(path + ": HDF5 built an image without its signature");
  const std::string block = h5_block(crc32_of(image.data(), image.size()), image.size());
  image.insert(image.begin(), block.begin(), block.end());
  write_file_atomically(path, std::string(image.begin(), image.end()));
}

}  // namespace jamscale
