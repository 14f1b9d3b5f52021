// The background file, version 1. All fields little-endian (the x86-64 host order):
//   char[8]  magic "CGBKGND1"
//   u32      version (1)
//   f64 x3   grid origin_m          f64  voxel_size_m      i32 x3  dims
//   u32      access face bitmask (bit i = AccessFace value i)
//   u64      workcell config content hash
//   i32      learned frames
//   u64      words per grid
//   u64[n]   static_occupied words  u64[n]  inaccessible_unknown words (BitGrid layout)
//   u64      FNV-1a 64 of every byte before it
#include <fmt/format.h>

#include <array>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "background/background_model.hpp"
#include "background/support.hpp"
#include "core/config_error.hpp"

namespace cellguard::background {

namespace {

constexpr char kMagic[8] = {'C', 'G', 'B', 'K', 'G', 'N', 'D', '1'};
constexpr uint32_t kVersion = 1;

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes.append(p, sizeof(T));
  }
  void put_words(const BitGrid& g) {
    bytes.append(reinterpret_cast<const char*>(g.words()), size_t(g.word_count()) * sizeof(uint64_t));
  }
  std::string bytes;
};

class Reader {
 public:
  Reader(const std::string& bytes, const std::filesystem::path& file) : bytes_(bytes), file_(file) {}
  template <class T>
  T get(const char* what) {
    T v;
    need(sizeof(T), what);
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  void get_words(BitGrid& g, const char* what) {
    const size_t n = size_t(g.word_count()) * sizeof(uint64_t);
    need(n, what);
    std::memcpy(g.words(), bytes_.data() + pos_, n);
    pos_ += n;
  }
  size_t pos() const { return pos_; }

 private:
  void need(size_t n, const char* what) {
    if (bytes_.size() - pos_ < n)
      throw ConfigError(fmt::format("background file '{}': truncated: expected {} more bytes for {}, found {}",
                                    file_.string(), n, what, bytes_.size() - pos_));
  }
  const std::string& bytes_;
  const std::filesystem::path& file_;
  size_t pos_ = 0;
};

uint32_t face_mask(const std::vector<AccessFace>& faces) {
  uint32_t m = 0;
  for (AccessFace f : faces) m |= 1u << unsigned(f);
  return m;
}

std::string describe_faces(uint32_t mask) {
  std::string s;
  for (unsigned i = 0; i <= unsigned(AccessFace::z_max); ++i)
    if (mask & (1u << i)) {
      if (!s.empty()) s.push_back(',');
      s.append(to_string(AccessFace(i)));
    }
  return fmt::format("[{}]", s);
}

std::string describe(const GridGeometry& g) {
  return fmt::format("origin ({}, {}, {}) m, voxel {} m, {}x{}x{} voxels", g.origin_m().x(), g.origin_m().y(),
                     g.origin_m().z(), g.voxel_size_m(), g.nx(), g.ny(), g.nz());
}

// Padding bits must be zero (the BitGrid invariant every kernel relies on).
bool padding_clean(const BitGrid& g) {
  const int W = g.words_per_row();
  const uint64_t mask = g.row_word_mask(W - 1);
  for (int64_t i = W - 1; i < g.word_count(); i += W)
    if (g.words()[i] & ~mask) return false;
  return true;
}

}  // namespace

void BackgroundModel::save(const std::filesystem::path& file) const {
  const GridGeometry& g = geometry();
  Writer w;
  w.bytes.append(kMagic, sizeof(kMagic));
  w.put(kVersion);
  w.put(g.origin_m().x()); w.put(g.origin_m().y()); w.put(g.origin_m().z());
  w.put(g.voxel_size_m());
  w.put(int32_t(g.nx())); w.put(int32_t(g.ny())); w.put(int32_t(g.nz()));
  w.put(face_mask(access_faces_));
  w.put(config_hash_);
  w.put(int32_t(learned_frames_));
  w.put(uint64_t(static_occupied_.word_count()));
  w.put_words(static_occupied_);
  w.put_words(inaccessible_unknown_);
  w.put(fnv1a64(w.bytes));
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw ConfigError(fmt::format("background file '{}': cannot open for writing", file.string()));
  out.write(w.bytes.data(), std::streamsize(w.bytes.size()));
  if (!out) throw ConfigError(fmt::format("background file '{}': write failed", file.string()));
}

BackgroundModel BackgroundModel::load(const std::filesystem::path& file, const WorkcellConfig& cfg) {
  const std::string name = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("background file '{}': cannot open for reading", name));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    throw ConfigError(fmt::format("background file '{}': not a cellguard background file (expected magic "
                                  "'CGBKGND1' at the start)", name));
  Reader r(bytes, file);
  r.get<std::array<char, 8>>("magic");
  const auto version = r.get<uint32_t>("version");
  if (version != kVersion)
    throw ConfigError(fmt::format("background file '{}': unsupported version {}, expected {}", name, version,
                                  kVersion));
  Vec3d origin;
  origin.x() = r.get<double>("grid origin");
  origin.y() = r.get<double>("grid origin");
  origin.z() = r.get<double>("grid origin");
  const auto voxel = r.get<double>("voxel size");
  Vec3i dims;
  dims.x() = r.get<int32_t>("grid dims");
  dims.y() = r.get<int32_t>("grid dims");
  dims.z() = r.get<int32_t>("grid dims");
  const auto faces = r.get<uint32_t>("access faces");
  const auto hash = r.get<uint64_t>("config hash");
  const auto frames = r.get<int32_t>("learned frames");
  const auto words = r.get<uint64_t>("word count");

  const GridGeometry expected = cfg.grid();
  const bool same_grid = origin == expected.origin_m() && voxel == expected.voxel_size_m() && dims == expected.dims();
  if (!same_grid)
    throw ConfigError(fmt::format(
        "background file '{}': grid geometry mismatch: expected {} (workcell '{}'), found origin ({}, {}, {}) m, "
        "voxel {} m, {}x{}x{} voxels; learn the background again for this workcell",
        name, describe(expected), cfg.source_name, origin.x(), origin.y(), origin.z(), voxel, dims.x(), dims.y(),
        dims.z()));
  if (faces != face_mask(cfg.access_faces))
    throw ConfigError(fmt::format("background file '{}': access faces mismatch: expected {} (workcell '{}'), found "
                                  "{}; learn the background again",
                                  name, describe_faces(face_mask(cfg.access_faces)), cfg.source_name,
                                  describe_faces(faces)));
  if (hash != cfg.content_hash)
    throw ConfigError(fmt::format("background file '{}': workcell config hash mismatch: expected {:#018x} (workcell "
                                  "'{}'), found {:#018x}; the workcell changed since the background was learned, "
                                  "learn it again",
                                  name, cfg.content_hash, cfg.source_name, hash));
  BitGrid occupied(expected), inaccessible(expected);
  if (words != uint64_t(occupied.word_count()))
    throw ConfigError(fmt::format("background file '{}': corrupt: expected {} words per grid, found {}", name,
                                  occupied.word_count(), words));
  r.get_words(occupied, "static_occupied grid");
  r.get_words(inaccessible, "inaccessible_unknown grid");
  const size_t body = r.pos();
  const auto checksum = r.get<uint64_t>("checksum");
  if (checksum != fnv1a64(std::string_view(bytes.data(), body)))
    throw ConfigError(fmt::format("background file '{}': corrupt: checksum mismatch", name));
  if (r.pos() != bytes.size())
    throw ConfigError(fmt::format("background file '{}': corrupt: {} unexpected bytes after the checksum", name,
                                  bytes.size() - r.pos()));
  if (!padding_clean(occupied) || !padding_clean(inaccessible))
    throw ConfigError(fmt::format("background file '{}': corrupt: padding bits set", name));
  if (frames < 1)
    throw ConfigError(fmt::format("background file '{}': corrupt: learned frames {}, expected >= 1", name, frames));
  return BackgroundModel(std::move(occupied), std::move(inaccessible), cfg.access_faces, hash, frames,
                         first_foot_layer(cfg.people, cfg.grid()));
}

}  // namespace cellguard::background
