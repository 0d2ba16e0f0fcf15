// Binding files (docs/binding-format.md): a 32-byte header (magic, version, payload size,
// FNV-1a checksum of the payload) and a payload of fixed-width little-endian fields.
#include "warpkit/io/binding_file.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "warpkit/core/errors.h"
#include "warpkit/io/animation.h"
#include "warpkit/io/atomic_file.h"
#include "warpkit/io/rig.h"
#include "warpkit/warps/points.h"
#include "warpkit/warps/surface.h"
#include "warpkit/warps/wires.h"
#include "warps/fingerprint.h"

namespace warpkit {

namespace {

constexpr char kMagic[8] = {'W', 'K', 'B', 'I', 'N', 'D', '\r', '\n'};
constexpr std::size_t kHeaderSize = 32;
/// point, source, span (u32), held (u8), u, v, falloff, corner, closest (3), direction (3),
/// falloff_gradient (3), arc, normal (3) (f64).
constexpr std::size_t kInfluenceSize = 3 * 4 + 1 + 17 * 8;

// ---- little-endian encoding ------------------------------------------------------------------

void put_u8(std::string& out, std::uint8_t v) { out.push_back(static_cast<char>(v)); }
void put_u32(std::string& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xffu));
}
void put_u64(std::string& out, std::uint64_t v) {
  for (int k = 0; k < 8; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xffu));
}
void put_f64(std::string& out, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  put_u64(out, bits);
}
std::uint64_t get_u64_at(const unsigned char* p) {
  std::uint64_t v = 0;
  for (int k = 0; k < 8; ++k) v |= static_cast<std::uint64_t>(p[k]) << (8 * k);
  return v;
}
std::uint32_t get_u32_at(const unsigned char* p) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(p[k]) << (8 * k);
  return v;
}

std::uint64_t bytes_hash(std::string_view bytes) {
  local::Fingerprint h;
  h.bytes(bytes.data(), bytes.size());
  return h.value();
}

void put_points(std::string& out, const PointMatrix& points) {
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    for (int c = 0; c < 3; ++c) put_f64(out, points(i, c));
}

void check_u32(std::size_t v, const char* what) {
  if (v > 0xffffffffull)
    throw std::invalid_argument(std::string("serialize_binding: ") + what +
                                " exceeds the format's 32-bit field");
}

/// `deformers[s]` and "the wires stage \"pull\"" for messages.
std::string stage_path(std::size_t s) { return "deformers[" + std::to_string(s) + "]"; }
std::string stage_words(const std::string& type, const std::string& name) {
  return "the " + type + " stage" + (name.empty() ? "" : " \"" + name + "\"");
}

bool binds(const Stage& stage) {
  return stage.enabled && dynamic_cast<const BoundDeformer*>(stage.warp.get()) != nullptr;
}

// ---- reading ----------------------------------------------------------------------------------

/// A bounds-checked little-endian reader over the payload; offsets in messages are file offsets.
class Reader {
 public:
  Reader(std::string_view bytes, std::size_t begin, const std::string& file)
      : data_(reinterpret_cast<const unsigned char*>(bytes.data())),
        size_(bytes.size()),
        at_(begin),
        file_(file) {}

  std::size_t offset() const { return at_; }
  std::size_t left() const { return size_ - at_; }
  [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
    throw InputError::at_byte(file_, offset, message);
  }
  void need(std::size_t n, const char* what) const {
    if (left() < n)
      fail(at_, std::string("corrupt binding: ") + what + " needs " + std::to_string(n) +
                    " bytes, the payload has " + std::to_string(left()) + " left");
  }
  std::uint8_t u8(const char* what) {
    need(1, what);
    return data_[at_++];
  }
  std::uint32_t u32(const char* what) {
    need(4, what);
    const std::uint32_t v = get_u32_at(data_ + at_);
    at_ += 4;
    return v;
  }
  std::uint64_t u64(const char* what) {
    need(8, what);
    const std::uint64_t v = get_u64_at(data_ + at_);
    at_ += 8;
    return v;
  }
  double f64(const char* what) {
    const std::size_t at = at_;
    const std::uint64_t bits = u64(what);
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) fail(at, std::string("corrupt binding: ") + what + " is not finite");
    return v;
  }
  std::string text(const char* what) {
    const std::uint32_t n = u32(what);
    need(n, what);
    std::string s(reinterpret_cast<const char*>(data_ + at_), n);
    at_ += n;
    return s;
  }
  /// A count of items of `item_size` bytes each that must still fit in the payload.
  std::size_t count(std::uint64_t n, std::size_t item_size, const char* what) const {
    if (n > left() / item_size)
      fail(at_, std::string("corrupt binding: ") + std::to_string(n) + " " + what +
                    " cannot fit in the " + std::to_string(left()) + " bytes left");
    return static_cast<std::size_t>(n);
  }
  PointMatrix points(std::size_t n, const char* what) {
    need(n * 24, what);
    PointMatrix p(static_cast<Eigen::Index>(n), 3);
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) p(static_cast<Eigen::Index>(i), c) = f64(what);
    return p;
  }
  Vec3 vec3(const char* what) {
    Vec3 v;
    for (int c = 0; c < 3; ++c) v[c] = f64(what);
    return v;
  }

 private:
  const unsigned char* data_;
  std::size_t size_, at_;
  const std::string& file_;
};

Influence read_influence(Reader& r, std::size_t owner) {
  const std::size_t at = r.offset();
  Influence inf;
  inf.point = r.u32("influence point");
  inf.source = r.u32("influence source");
  inf.span = r.u32("influence span");
  inf.held = r.u8("influence held");
  inf.u = r.f64("influence u");
  inf.v = r.f64("influence v");
  inf.falloff = r.f64("influence falloff");
  inf.corner = r.f64("influence corner");
  inf.closest = r.vec3("influence closest");
  inf.direction = r.vec3("influence direction");
  inf.falloff_gradient = r.vec3("influence falloff_gradient");
  inf.arc = r.f64("influence arc");
  inf.normal = r.vec3("influence normal");
  if (inf.point != owner)
    r.fail(at, "corrupt binding: an influence of point " + std::to_string(owner) + " names point " +
                   std::to_string(inf.point));
  if (inf.held > (Influence::held_u | Influence::held_v))
    r.fail(at, "corrupt binding: influence held flags " + std::to_string(inf.held));
  if (!(inf.u >= 0 && inf.u <= 1 && inf.v >= 0 && inf.v <= 1))
    r.fail(at, "corrupt binding: influence parameters outside [0, 1]");
  if (!(inf.corner == -1 || (inf.corner >= 0 && inf.corner <= 1)))
    r.fail(at, "corrupt binding: influence corner outside [0, 1] and not -1");
  return inf;
}

/// Influences that index past the stage's reference set (wires, spans, points, patches).
void check_fits(const StoredBinding& stored, std::size_t s, const Warp& warp) {
  const Binding& b = stored.binding.stages[s];
  auto fail = [&](std::size_t k, const std::string& what) {
    throw InputError::at_path(stored.source_name, stage_path(s),
                              stage_words(warp.type(), stored.stages[s].name) + ": influence " +
                                  std::to_string(k) + " " + what +
                                  ": the binding does not fit the stage's reference set");
  };
  for (std::size_t k = 0; k < b.influences.size(); ++k) {
    const Influence& inf = b.influences[k];
    if (const auto* w = dynamic_cast<const WireDeformer*>(&warp)) {
      if (inf.source >= w->wire_count()) fail(k, "names wire " + std::to_string(inf.source));
      const std::size_t spans = w->wire(inf.source).reference.spans().size();
      if (inf.span >= spans) fail(k, "names span " + std::to_string(inf.span));
    } else if (const auto* p = dynamic_cast<const PointDeformer*>(&warp)) {
      if (inf.source >= p->reference().size())
        fail(k, "names reference point " + std::to_string(inf.source));
    } else if (const auto* f = dynamic_cast<const SurfaceDeformer*>(&warp)) {
      if (inf.span >= f->reference().patches().size())
        fail(k, "names patch " + std::to_string(inf.span));
    }
  }
}

}  // namespace

std::uint64_t points_hash(ConstPointsView points) {
  // FNV-1a over the little-endian bytes, encoded a block at a time.
  local::Fingerprint h;
  std::string block;
  block.reserve(3 * 8 * 1024);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    for (int c = 0; c < 3; ++c) put_f64(block, points(i, c));
    if (block.size() >= 3 * 8 * 1024 || i + 1 == points.rows()) {
      h.bytes(block.data(), block.size());
      block.clear();
    }
  }
  return h.value();
}

std::string serialize_binding(const Rig& rig, const RigBinding& binding) {
  if (binding.stages.size() != rig.size())
    throw std::invalid_argument("serialize_binding: the binding has " +
                                std::to_string(binding.stages.size()) + " stages, the rig " +
                                std::to_string(rig.size()));
  const std::size_t n = binding.point_count();
  std::string payload;
  put_u64(payload, n);
  const ConstPointsView rest(binding.rest.data(), binding.rest.rows(), 3);
  put_u64(payload, points_hash(rest));
  put_points(payload, binding.rest);
  check_u32(rig.size(), "the stage count");
  put_u32(payload, static_cast<std::uint32_t>(rig.size()));
  for (std::size_t s = 0; s < rig.size(); ++s) {
    const Stage& stage = rig.stage(s);
    const std::string type = stage.warp->type();
    check_u32(type.size(), "a type name");
    check_u32(stage.name.size(), "a stage name");
    put_u32(payload, static_cast<std::uint32_t>(type.size()));
    payload += type;
    put_u32(payload, static_cast<std::uint32_t>(stage.name.size()));
    payload += stage.name;
    const Binding& b = binding.stages[s];
    const bool bound = !b.offsets.empty();
    put_u8(payload, bound ? 1 : 0);
    if (!bound) continue;
    if (b.offsets.size() != n + 1 || b.point_count() != n || b.offsets[0] != 0 ||
        b.offsets[n] != b.influences.size())
      throw std::invalid_argument("serialize_binding: stage " + std::to_string(s) +
                                  "'s binding is malformed (offsets)");
    put_u64(payload, b.fingerprint);
    put_u64(payload, points_hash(ConstPointsView(b.rest.data(), b.rest.rows(), 3)));
    put_points(payload, b.rest);
    put_u64(payload, b.influences.size());
    for (std::size_t o : b.offsets) put_u64(payload, o);
    for (const Influence& inf : b.influences) {
      put_u32(payload, inf.point);
      put_u32(payload, inf.source);
      put_u32(payload, inf.span);
      put_u8(payload, inf.held);
      for (double v : {inf.u, inf.v, inf.falloff, inf.corner}) put_f64(payload, v);
      for (const Vec3* v : {&inf.closest, &inf.direction, &inf.falloff_gradient})
        for (int c = 0; c < 3; ++c) put_f64(payload, (*v)[c]);
      put_f64(payload, inf.arc);
      for (int c = 0; c < 3; ++c) put_f64(payload, inf.normal[c]);
    }
  }
  std::string out(kMagic, sizeof kMagic);
  put_u32(out, binding_format_version);
  put_u32(out, 0);  // flags: none defined
  put_u64(out, payload.size());
  put_u64(out, bytes_hash(payload));
  return out + payload;
}

void write_binding(const Rig& rig, const RigBinding& binding, const std::string& path,
                   const RunOptions& run) {
  write_file_atomically(path, serialize_binding(rig, binding), run);
}

StoredBinding parse_binding(std::string_view bytes, const std::string& source_name) {
  const auto fail = [&](std::size_t offset, const std::string& message) {
    throw InputError::at_byte(source_name, offset, message);
  };
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.empty()) throw InputError::in_file(source_name, "empty file");
  if (std::memcmp(bytes.data(), kMagic, std::min(bytes.size(), sizeof kMagic)) != 0)
    fail(0, "not a warpkit binding file (wrong magic; written by `warpkit bind`)");
  if (bytes.size() < kHeaderSize)
    fail(bytes.size(), "truncated header: " + std::to_string(kHeaderSize) +
                           " bytes needed, the file has " + std::to_string(bytes.size()));
  const std::uint32_t version = get_u32_at(data + 8);
  if (version != binding_format_version)
    fail(8, "format version " + std::to_string(version) + " is not supported (this warpkit reads " +
                "version " + std::to_string(binding_format_version) + ")");
  if (const std::uint32_t flags = get_u32_at(data + 12); flags != 0)
    fail(12, "unknown flags " + std::to_string(flags) + " (version 1 defines none)");
  const std::uint64_t declared = get_u64_at(data + 16);
  const std::size_t actual = bytes.size() - kHeaderSize;
  if (declared > actual)
    fail(bytes.size(), "truncated: the header announces " + std::to_string(declared) +
                           " payload bytes, the file has " + std::to_string(actual));
  if (declared < actual)
    fail(kHeaderSize + declared,
         std::to_string(actual - declared) + " bytes after the payload the header announces");
  if (bytes_hash(bytes.substr(kHeaderSize)) != get_u64_at(data + 24))
    fail(24, "checksum mismatch: the file is corrupt (changed after `warpkit bind` wrote it)");

  StoredBinding stored;
  stored.source_name = source_name;
  Reader r(bytes, kHeaderSize, source_name);
  const std::size_t n = r.count(r.u64("point count"), 24, "points");
  const std::size_t hash_at = r.offset();
  const std::uint64_t positions = r.u64("positions hash");
  RigBinding& rb = stored.binding;
  rb.rest = r.points(n, "positions");
  if (points_hash(ConstPointsView(rb.rest.data(), rb.rest.rows(), 3)) != positions)
    fail(hash_at, "corrupt binding: the positions hash does not match the positions");
  // Each stage record takes at least 9 bytes (two lengths and the bound flag).
  const std::size_t stages = r.count(r.u32("stage count"), 9, "stages");
  rb.stages.resize(stages);
  stored.stages.resize(stages);
  for (std::size_t s = 0; s < stages; ++s) {
    StoredBinding::Stage& st = stored.stages[s];
    st.type = r.text("stage type");
    st.name = r.text("stage name");
    const std::size_t flag_at = r.offset();
    const std::uint8_t bound = r.u8("bound flag");
    if (bound > 1) fail(flag_at, "corrupt binding: bound flag " + std::to_string(bound));
    st.bound = bound == 1;
    if (!st.bound) continue;
    Binding& b = rb.stages[s];
    b.fingerprint = r.u64("bind fingerprint");
    const std::size_t input_at = r.offset();
    const std::uint64_t input = r.u64("input points hash");
    b.rest = r.points(n, "input points");
    if (points_hash(ConstPointsView(b.rest.data(), b.rest.rows(), 3)) != input)
      fail(input_at, "corrupt binding: " + stage_path(s) +
                         "'s input points hash does not match its input points");
    const std::size_t m = r.count(r.u64("influence count"), kInfluenceSize, "influences");
    r.need((n + 1) * 8, "offsets");
    b.offsets.resize(n + 1);
    for (std::size_t i = 0; i <= n; ++i) {
      const std::size_t at = r.offset();
      b.offsets[i] = r.u64("offset");
      if ((i == 0 && b.offsets[0] != 0) || (i > 0 && b.offsets[i] < b.offsets[i - 1]) ||
          b.offsets[i] > m || (i == n && b.offsets[n] != m))
        fail(at, "corrupt binding: " + stage_path(s) + "'s offsets[" + std::to_string(i) +
                     "] out of order");
    }
    r.need(m * kInfluenceSize, "influences");
    b.influences.reserve(m);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = b.offsets[i]; k < b.offsets[i + 1]; ++k)
        b.influences.push_back(read_influence(r, i));
  }
  if (r.left() != 0)
    fail(r.offset(),
         "corrupt binding: " + std::to_string(r.left()) + " bytes after the last stage");
  return stored;
}

StoredBinding read_binding(const std::string& path) { return parse_binding(read_file(path), path); }

void check_binding(const StoredBinding& stored, const Rig& rig) {
  const std::string& file = stored.source_name;
  if (stored.stages.size() != rig.size())
    throw InputError::in_file(file, "the binding was made for a rig of " +
                                        std::to_string(stored.stages.size()) +
                                        " stages, this rig has " + std::to_string(rig.size()));
  for (std::size_t s = 0; s < rig.size(); ++s) {
    const Stage& stage = rig.stage(s);
    const StoredBinding::Stage& st = stored.stages[s];
    const std::string type = stage.warp->type();
    const auto fail = [&](const std::string& message) {
      throw InputError::at_path(file, stage_path(s), message);
    };
    if (st.type != type)
      fail("the binding was made with " + stage_words(st.type, st.name) + " here, the rig has " +
           stage_words(type, stage.name) + " (another rig or another stage order)");
    if (st.name != stage.name)
      fail("the binding was made with " + stage_words(st.type, st.name) + " here, the rig has " +
           stage_words(type, stage.name) + " (another stage order?)");
    if (binds(stage) && !st.bound)
      fail(stage_words(type, stage.name) +
           ": the binding file holds no binding for it (was it disabled at bind time?)");
    if (!binds(stage) && st.bound)
      fail(stage_words(type, stage.name) +
           ": the binding file holds a binding for it, but the rig does not bind it (disabled)");
    if (!st.bound) continue;
    const auto& bound = dynamic_cast<const BoundDeformer&>(*stage.warp);
    if (stored.binding.stages[s].fingerprint != bound.bind_fingerprint())
      fail(stage_words(type, stage.name) +
           ": bind fingerprint differs: its bind-time parameters (reference set, radius, "
           "falloff, mode, ...) are not the ones it was bound with; bind again (warpkit bind)");
  }
}

RigBinding reuse_binding(const StoredBinding& stored, const Rig& rig, ConstPointsView positions,
                         VertexWeights weights) {
  check_binding(stored, rig);
  for (std::size_t s = 0; s < rig.size(); ++s)
    if (stored.stages[s].bound) check_fits(stored, s, *rig.stage(s).warp);
  const std::string& file = stored.source_name;
  const std::size_t n = stored.binding.point_count();
  if (static_cast<std::size_t>(positions.rows()) != n)
    throw InputError::in_file(file, "the binding was made for a mesh of " + std::to_string(n) +
                                        " points, this one has " +
                                        std::to_string(positions.rows()) + " (another mesh)");
  if (points_hash(positions) !=
      points_hash(ConstPointsView(stored.binding.rest.data(), stored.binding.rest.rows(), 3)))
    throw InputError::in_file(file,
                              "input positions hash differs: the binding was made for another "
                              "mesh (or other vertex positions or order); bind again (warpkit "
                              "bind)");
  RigBinding b = stored.binding;
  b.rest = positions;
  b.weights = std::move(weights);
  b.weights.stages.resize(rig.size());
  b.rebound.clear();
  b.reuse_only = file;
  return b;
}

void check_binding_frames(const StoredBinding& stored, const AnimatedRig& rig,
                          const std::vector<double>& times, const std::vector<long long>& frames) {
  if (times.empty()) return;
  const Rig first = rig.at(times.front());
  std::vector<std::string> first_text(first.size());
  for (std::size_t s = 0; s < first.size(); ++s) first_text[s] = serialize_stage(first, s);
  for (std::size_t i = 0; i < times.size(); ++i) {
    const Rig at = i == 0 ? first : rig.at(times[i]);
    const std::string frame = " (at frame " + std::to_string(frames.at(i)) + ")";
    try {
      check_binding(stored, at);
    } catch (const InputError& e) {
      throw InputError::at_path(e.file(), e.location(), e.message() + frame);
    }
    if (i == 0) continue;
    std::size_t changed = at.size();  // the first stage whose text differs from the first frame's
    for (std::size_t s = 0; s < at.size() && changed == at.size(); ++s)
      if (serialize_stage(at, s) != first_text[s]) changed = s;
    for (std::size_t s = changed + 1; s < at.size(); ++s)
      if (binds(at.stage(s)))
        throw InputError::at_path(
            stored.source_name, stage_path(s),
            stage_words(at.stage(s).warp->type(), at.stage(s).name) +
                ": its input changes: " + stage_path(changed) + " before it is animated" + frame +
                "; a stored binding serves only frames whose bound stages keep their input and "
                "bind-time parameters (animate without --binding rebinds it)");
  }
}

}  // namespace warpkit
