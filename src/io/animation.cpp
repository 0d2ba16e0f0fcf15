// Keyframed rigs, frame ranges and patterns, the bound frame loop (io/animation.h,
// docs/animation.md).
#include "warpkit/io/animation.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "io/json_reader.h"
#include "io/rig_json.h"
#include "warpkit/core/errors.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/mesh/domain_check.h"

namespace warpkit {

struct AnimatedRig::Tree {
  nlohmann::json root;
  std::string file;
};

AnimatedRig::AnimatedRig() {
  auto tree = std::make_shared<Tree>();
  tree->root = nlohmann::json::object();
  tree->root["deformers"] = nlohmann::json::array();
  tree->file = "<rig>";
  tree_ = std::move(tree);
}

const std::string& AnimatedRig::source_name() const { return tree_->file; }

Rig AnimatedRig::at(double time) const {
  const json::TrackContext context{time, nullptr, nullptr};
  return rig_detail::rig_from_json(tree_->root, tree_->file, &context);
}

AnimatedRig AnimatedRig::from_tree(std::shared_ptr<Tree> tree) {
  AnimatedRig rig;
  // The first reading finds the tracks and their key times; the readings at the first and the
  // last key time check the values at both ends (in between, at() reports out-of-range values).
  std::vector<double> times;
  const json::TrackContext find{0.0, &rig.tracks_, &times};
  rig_detail::rig_from_json(tree->root, tree->file, &find);
  if (!times.empty()) {
    rig.first_key_ = *std::min_element(times.begin(), times.end());
    rig.last_key_ = *std::max_element(times.begin(), times.end());
    for (const double t : {rig.first_key_, rig.last_key_}) {
      const json::TrackContext check{t, nullptr, nullptr};
      rig_detail::rig_from_json(tree->root, tree->file, &check);
    }
  }
  rig.tree_ = std::move(tree);
  return rig;
}

AnimatedRig parse_animated_rig(std::string_view text, const std::string& source_name) {
  auto tree = std::make_shared<AnimatedRig::Tree>();
  tree->root = json::parse(text, source_name);
  tree->file = source_name;
  return AnimatedRig::from_tree(std::move(tree));
}

AnimatedRig read_animated_rig(const std::string& path) {
  auto tree = std::make_shared<AnimatedRig::Tree>();
  tree->root = json::parse_file(path);
  tree->file = path;
  return AnimatedRig::from_tree(std::move(tree));
}

// ---------------------------------------------------------------------------------------------

std::vector<long long> FrameRange::frames() const {
  std::vector<long long> out;
  for (long long f = start; f <= end; f += step) out.push_back(f);
  return out;
}

FrameRange parse_frame_range(std::string_view text, double fps, const std::string& option) {
  const auto bad = [&](const std::string& why) {
    return InputError::in_file(option, why + " (expected START:END[:STEP], whole numbers, e.g. "
                                             "1:48 or 0:96:2), got \"" + std::string(text) + "\"");
  };
  std::vector<long long> parts;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t colon = text.find(':', begin);
    const std::string_view part =
        text.substr(begin, colon == std::string_view::npos ? std::string_view::npos : colon - begin);
    long long v = 0;
    const auto r = std::from_chars(part.data(), part.data() + part.size(), v);
    if (part.empty() || r.ec != std::errc() || r.ptr != part.data() + part.size())
      throw bad("not a whole number: \"" + std::string(part) + "\"");
    parts.push_back(v);
    if (colon == std::string_view::npos) break;
    begin = colon + 1;
  }
  if (parts.size() < 2 || parts.size() > 3) throw bad("two or three numbers");
  FrameRange range;
  range.start = parts[0];
  range.end = parts[1];
  range.step = parts.size() == 3 ? parts[2] : 1;
  range.fps = fps;
  if (range.end < range.start) throw bad("END is before START");
  if (range.step < 1) throw bad("STEP must be at least 1");
  if (!(fps > 0) || !std::isfinite(fps))
    throw InputError::in_file("--fps", "must be a positive number of frames per second");
  return range;
}

namespace {

/// Where the frame-number conversion of `pattern` is: [begin, end) of `%[0][width]d`, flag and
/// width; npos when there is none. \throw InputError for a second one or another conversion.
struct Conversion {
  std::size_t begin = std::string::npos, end = 0;
  bool zero = false;
  int width = 0;
};

Conversion find_conversion(const std::string& pattern) {
  Conversion found;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      ++i;
      continue;
    }
    Conversion c;
    c.begin = i;
    std::size_t k = i + 1;
    if (k < pattern.size() && pattern[k] == '0') {
      c.zero = true;
      ++k;
    }
    while (k < pattern.size() && pattern[k] >= '0' && pattern[k] <= '9' && c.width < 100)
      c.width = c.width * 10 + (pattern[k++] - '0');
    if (k >= pattern.size() || pattern[k] != 'd' || c.width >= 100)
      throw InputError::in_file(pattern,
                                "a frame pattern is %d, %4d or %04d (write %% for a percent sign)");
    if (found.begin != std::string::npos)
      throw InputError::in_file(pattern, "holds two frame numbers (%d); one is expected");
    c.end = k + 1;
    found = c;
    i = k;
  }
  return found;
}

std::string unescape(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '%' && i + 1 < text.size() && text[i + 1] == '%') ++i;
  }
  return out;
}

}  // namespace

bool has_frame_pattern(const std::string& pattern) {
  try {
    return find_conversion(pattern).begin != std::string::npos;
  } catch (const InputError&) {
    return true;  // a malformed one: frame_path names the problem
  }
}

std::string frame_path(const std::string& pattern, long long frame) {
  const Conversion c = find_conversion(pattern);
  if (c.begin == std::string::npos)
    throw InputError::in_file(pattern, "holds no frame number (e.g. frame_%04d.obj)");
  std::string digits = std::to_string(frame < 0 ? -frame : frame);
  const std::size_t sign = frame < 0 ? 1 : 0;
  std::string number;
  const std::size_t width = static_cast<std::size_t>(c.width);
  if (c.zero && digits.size() + sign < width)
    number = std::string(frame < 0 ? "-" : "") + std::string(width - digits.size() - sign, '0') +
             digits;
  else
    number = (frame < 0 ? "-" : "") + digits;
  if (number.size() < width) number = std::string(width - number.size(), ' ') + number;
  return unescape(pattern.substr(0, c.begin)) + number + unescape(pattern.substr(c.end));
}

// ---------------------------------------------------------------------------------------------

MeshAnimator::MeshAnimator(AnimatedRig rig, Mesh rest, double bind_time, const RunOptions& run)
    : rig_(std::move(rig)), rest_(std::move(rest)) {
  binding_ = bind(rig_.at(bind_time),
                  points_view(static_cast<const double*>(rest_.positions.data()),
                              rest_.vertex_count()),
                  run);
}

Mesh MeshAnimator::deform(const Rig& rig, const RunOptions& run) {
  Mesh mesh = rest_;
  deform_mesh(mesh, rig, binding_, run);
  return mesh;
}

void MeshAnimator::check_frame(const Rig& rig, long long frame, const FrameWarning& warn) {
  const PointSetName points{"vertices", "vertex", rest_.source_name};
  const std::string at_frame = " (at frame " + std::to_string(frame) + ")";
  std::vector<DomainFinding> findings;
  try {
    findings = check_domain(rig, binding_);
  } catch (const InputError& e) {  // e.g. a stored binding this frame cannot reuse
    throw InputError::at_path(e.file(), e.location(), e.message() + at_frame);
  }
  for (const DomainFinding& f : findings) {
    if (f.invalid)
      throw InputError::at_path(rig_.source_name(), f.path(),
                                describe(f, points) + at_frame);
    if (warn) warn(rig_.source_name() + ": " + f.path() + ": " + describe(f, points));
  }
}

std::string MeshAnimator::write_frame(long long frame, const FrameRange& range,
                                      const std::string& pattern, const FrameWarning& warn,
                                      const RunOptions& run) {
  const std::string path = frame_path(pattern, frame);
  const Rig rig = rig_at(range.time(frame));
  check_frame(rig, frame, warn);
  write_mesh(deform(rig, run), path, run);
  return path;
}

}  // namespace warpkit
