#include "usv/planner/shared_grid.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace usv::planner {

namespace {

// Bump when the file layout or the rasteriser's output changes: old files are then
// simply not found (another key) rather than misread.
constexpr std::uint32_t kFormatVersion = 1;
constexpr char kMagic[8] = {'U', 'S', 'V', 'G', 'R', 'I', 'D', '\0'};

struct Header {
  char magic[8];
  std::uint32_t version;
  std::uint32_t header_bytes;
  std::uint64_t key;
  std::int32_t width;
  std::int32_t height;
  double resolution_m;
  double origin_x;
  double origin_y;
  std::uint64_t words;
  std::uint64_t checksum;
  std::uint8_t reserved[128 - 72];  // the bits start 128 bytes in (cache-line aligned)
};
static_assert(sizeof(Header) == 128, "grid file header is 128 bytes");

// FNV-1a over 64-bit words, with a final mix.
class Hash64 {
 public:
  void add(std::uint64_t v) {
    h_ ^= v;
    h_ *= 0x100000001b3ULL;
  }
  void add(double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    add(bits);
  }
  std::uint64_t value() const {
    std::uint64_t z = h_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

std::uint64_t checksum(const std::uint64_t* words, std::size_t n) {
  Hash64 h;
  for (std::size_t i = 0; i < n; ++i) h.add(words[i]);
  return h.value();
}

std::string hexKey(std::uint64_t key) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(key));
  return text;
}

std::string errnoText() { return std::strerror(errno); }

struct Mapping {
  void* data = nullptr;
  std::size_t size = 0;
  ~Mapping() {
    if (data) munmap(data, size);
  }
};

// Maps a file read-only; nullptr with `why` set when it cannot be opened or mapped.
std::shared_ptr<Mapping> mapFile(const std::string& file, std::string& why) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    why = errno == ENOENT ? "" : "cannot open: " + errnoText();
    return nullptr;
  }
  struct stat st {};
  if (fstat(fd, &st) != 0 || st.st_size < static_cast<off_t>(sizeof(Header))) {
    why = "shorter than its header";
    ::close(fd);
    return nullptr;
  }
  auto m = std::make_shared<Mapping>();
  m->size = static_cast<std::size_t>(st.st_size);
  void* p = mmap(nullptr, m->size, PROT_READ, MAP_SHARED, fd, 0);
  ::close(fd);
  if (p == MAP_FAILED) {
    why = "cannot map: " + errnoText();
    return nullptr;
  }
  m->data = p;
  return m;
}

// The grid of a mapped file, or why it is not a valid file for `key`.
std::string validate(const Mapping& m, std::uint64_t key) {
  const Header& h = *static_cast<const Header*>(m.data);
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0) return "not a grid file (bad magic)";
  if (h.version != kFormatVersion || h.header_bytes != sizeof(Header)) return "another format version";
  if (h.key != key) return "another map's key";
  if (h.width <= 0 || h.height <= 0 || !(h.resolution_m > 0.0)) return "bad grid size in the header";
  const std::size_t words = OccupancyGrid::bitWords(h.width, h.height);
  if (h.words != words || m.size != sizeof(Header) + words * sizeof(std::uint64_t)) return "truncated or wrong size";
  const auto* bits = reinterpret_cast<const std::uint64_t*>(static_cast<const char*>(m.data) + sizeof(Header));
  if (checksum(bits, words) != h.checksum) return "checksum mismatch (corrupt)";
  return {};
}

OccupancyGrid viewOf(const std::shared_ptr<Mapping>& m) {
  const Header& h = *static_cast<const Header*>(m->data);
  const auto* bits = reinterpret_cast<const std::uint64_t*>(static_cast<const char*>(m->data) + sizeof(Header));
  return OccupancyGrid::view(h.width, h.height, h.resolution_m, {h.origin_x, h.origin_y}, m, bits);
}

void writeAll(int fd, const void* data, std::size_t n, const std::string& file) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(file + ": cannot write the grid file: " + errnoText());
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

// Holds an exclusive flock on a lock file for its lifetime.
class FileLock {
 public:
  explicit FileLock(const std::string& file) {
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
    if (fd_ < 0) throw std::runtime_error(file + ": cannot open the grid lock file: " + errnoText());
    while (flock(fd_, LOCK_EX) != 0) {
      if (errno != EINTR) {
        ::close(fd_);
        throw std::runtime_error(file + ": cannot lock: " + errnoText());
      }
    }
  }
  ~FileLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace

std::uint64_t sharedGridKey(const geom::Aabb& bounds, const std::vector<geom::Obstacle>& obstacles,
                            double resolution_m) {
  Hash64 h;
  h.add(static_cast<std::uint64_t>(kFormatVersion));
  h.add(bounds.min.x);
  h.add(bounds.min.y);
  h.add(bounds.max.x);
  h.add(bounds.max.y);
  h.add(resolution_m);
  h.add(static_cast<std::uint64_t>(obstacles.size()));
  for (const geom::Obstacle& o : obstacles) {
    h.add(o.inflation_m());
    if (const geom::Circle* c = o.circle()) {
      h.add(std::uint64_t{1});
      h.add(c->centre.x);
      h.add(c->centre.y);
      h.add(c->radius_m);
    } else {
      const geom::Polygon& poly = *o.polygon();
      h.add(std::uint64_t{2});
      h.add(static_cast<std::uint64_t>(poly.size()));
      for (const geom::Vec2& v : poly.vertices()) {
        h.add(v.x);
        h.add(v.y);
      }
    }
  }
  return h.value();
}

std::string defaultSharedGridDir() {
  if (const char* dir = std::getenv("USV_SHARED_GRID_DIR"); dir && *dir) {
    return std::string(dir) == "off" ? std::string() : std::string(dir);
  }
  if (const char* run = std::getenv("XDG_RUNTIME_DIR"); run && *run) return std::string(run) + "/usv-grid";
  const std::string uid = std::to_string(getuid());
  struct stat st {};
  if (stat("/dev/shm", &st) == 0 && S_ISDIR(st.st_mode)) return "/dev/shm/usv-grid-" + uid;
  return "/tmp/usv-grid-" + uid;
}

std::string checkSharedGridFile(const std::string& file, std::uint64_t key) {
  std::string why;
  const std::shared_ptr<Mapping> m = mapFile(file, why);
  if (!m) return why.empty() ? "missing" : why;
  return validate(*m, key);
}

SharedGrid openSharedGrid(const std::string& dir, std::uint64_t key, const std::function<OccupancyGrid()>& build) {
  if (dir.empty()) throw std::runtime_error("shared grid: no directory given");
  if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST) {
    throw std::runtime_error(dir + ": cannot create the shared grid directory: " + errnoText());
  }
  // Under a world-writable parent (/dev/shm, /tmp) another user could have made it: use
  // only a real directory of ours that nobody else can write to.
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    throw std::runtime_error(dir + ": the shared grid directory is not a directory");
  }
  if (st.st_uid != ::getuid() || (st.st_mode & (S_IWGRP | S_IWOTH)) != 0) {
    throw std::runtime_error(dir +
                             ": the shared grid directory must belong to this user and not be writable by others");
  }
  SharedGrid out;
  out.file = dir + "/usv-grid-" + hexKey(key) + ".bin";
  auto tryMap = [&](std::string& why) -> bool {
    const std::shared_ptr<Mapping> m = mapFile(out.file, why);
    if (!m) return false;
    why = validate(*m, key);
    if (!why.empty()) return false;
    out.grid = viewOf(m);
    return true;
  };
  std::string why;
  if (tryMap(why)) return out;  // the common case: another process built it
  const FileLock lock(dir + "/usv-grid-" + hexKey(key) + ".lock");
  // Whoever held the lock may have built it meanwhile.
  if (tryMap(why)) return out;
  out.rebuilt_because = why;

  const OccupancyGrid grid = build();
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.version = kFormatVersion;
  h.header_bytes = sizeof(Header);
  h.key = key;
  h.width = grid.width();
  h.height = grid.height();
  h.resolution_m = grid.resolution_m();
  h.origin_x = grid.origin_m().x;
  h.origin_y = grid.origin_m().y;
  h.words = OccupancyGrid::bitWords(grid.width(), grid.height());
  h.checksum = checksum(grid.bits(), h.words);
  const std::string temp = out.file + ".tmp." + std::to_string(getpid());
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) throw std::runtime_error(temp + ": cannot create the grid file: " + errnoText());
  try {
    writeAll(fd, &h, sizeof h, temp);
    writeAll(fd, grid.bits(), h.words * sizeof(std::uint64_t), temp);
  } catch (...) {
    ::close(fd);
    ::unlink(temp.c_str());
    throw;
  }
  if (::close(fd) != 0 || ::rename(temp.c_str(), out.file.c_str()) != 0) {
    const std::string error = errnoText();
    ::unlink(temp.c_str());
    throw std::runtime_error(out.file + ": cannot put the grid file in place: " + error);
  }
  out.built = true;
  if (!tryMap(why)) throw std::runtime_error(out.file + ": the grid file just written is unusable: " + why);
  return out;
}

}  // namespace usv::planner
