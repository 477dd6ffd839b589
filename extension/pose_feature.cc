#include "pose_feature.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "motion/kinematics.h"

namespace motion::sql::pose {
namespace {

constexpr const char* kRoleNames[kEffectors] = {"head", "left_hand", "right_hand", "left_foot", "right_foot"};
constexpr double kLimbShare = 0.25;    // two ends are on different limbs when they part this far (share of the body)
constexpr double kAnkleShare = 0.04;   // a foot's toe vector starts this far up its chain (share of the height)
constexpr double kStanceShare = 0.03;  // a foot this near its lowest stands (share of the body)
constexpr double kBaseShare = 0.02;    // a limb's base: its first node this far from its branch (share of the height)

// The decoded clip's world positions and root rotations, frame-major.
struct Posed {
  int nodes = 0;
  int frames = 0;
  std::vector<Eigen::Vector3d> p;         // frames x nodes
  std::vector<Eigen::Matrix3d> rotation;  // frames x nodes
  const Eigen::Vector3d& at(int f, int n) const {
    return p[static_cast<std::size_t>(f) * static_cast<std::size_t>(nodes) + static_cast<std::size_t>(n)];
  }
  const Eigen::Matrix3d& rot(int f, int n) const {
    return rotation[static_cast<std::size_t>(f) * static_cast<std::size_t>(nodes) + static_cast<std::size_t>(n)];
  }
};

Posed pose_all(const Clip& clip) {
  Posed out;
  out.nodes = clip.skeleton.node_count();
  out.frames = clip.frames;
  const auto count = static_cast<std::size_t>(out.nodes) * static_cast<std::size_t>(out.frames);
  out.p.resize(count);
  out.rotation.resize(count);
  std::vector<Transform> t;
  for (int f = 0; f < clip.frames; ++f) {
    world_transforms(clip.skeleton, clip.frame(f), clip.position_rule, &t);
    for (int n = 0; n < out.nodes; ++n) {
      const std::size_t i =
          static_cast<std::size_t>(f) * static_cast<std::size_t>(out.nodes) + static_cast<std::size_t>(n);
      out.p[i] = t[static_cast<std::size_t>(n)].translation;
      out.rotation[i] = t[static_cast<std::size_t>(n)].rotation;
    }
  }
  return out;
}

bool is_ancestor(const Skeleton& sk, int a, int n) {
  for (; n >= 0; n = sk.nodes[static_cast<std::size_t>(n)].parent) {
    if (n == a) return true;
  }
  return false;
}

int common_ancestor(const Skeleton& sk, int a, int b) {
  for (; a >= 0; a = sk.nodes[static_cast<std::size_t>(a)].parent) {
    if (is_ancestor(sk, a, b)) return a;
  }
  return -1;
}

// The length of the chain from node n up to its ancestor a (the OFFSETs' lengths).
double chain_length(const Skeleton& sk, int n, int a) {
  double len = 0;
  for (; n >= 0 && n != a; n = sk.nodes[static_cast<std::size_t>(n)].parent) {
    len += sk.nodes[static_cast<std::size_t>(n)].offset.norm();
  }
  return len;
}

Eigen::Vector3d horizontal(const Eigen::Vector3d& v) { return {v.x(), 0.0, v.z()}; }

// The root's heading in frame f: its forward direction, horizontal, unit (+Z when it points up or down).
Eigen::Vector3d heading(const Posed& s, const Roles& r, int f) {
  const Eigen::Vector3d fwd =
      s.rot(f, r.root) * Eigen::Vector3d(r.forward_local[0], r.forward_local[1], r.forward_local[2]);
  const Eigen::Vector3d h = horizontal(fwd);
  const double n = h.norm();
  return n > 1e-9 ? Eigen::Vector3d(h / n) : Eigen::Vector3d(0, 0, 1);
}

// Up x heading: the character's left (Y up, right-handed axes, as BVH).
Eigen::Vector3d left_of(const Eigen::Vector3d& h) { return {h.z(), 0.0, -h.x()}; }

Status not_humanoid(const std::string& what) {
  return Status(ErrorCode::kInvalidArgument,
                "pose features need a head, two hands and two feet among the skeleton's chain ends: " + what);
}

StatusOr<Roles> roles_of(const Clip& clip, const Posed& s) {
  const Skeleton& sk = clip.skeleton;
  if (clip.frames <= 0) return not_humanoid("the clip has no frames");
  std::vector<int> ends;
  for (int n = 0; n < sk.node_count(); ++n) {
    if (sk.nodes[static_cast<std::size_t>(n)].children.empty()) ends.push_back(n);
  }
  if (ends.size() < static_cast<std::size_t>(kEffectors)) {
    return not_humanoid("it has " + std::to_string(ends.size()) + " chain ends");
  }
  // Mean height of each end over the clip: the lowest is a foot.
  std::vector<double> height(static_cast<std::size_t>(sk.node_count()), 0.0);
  for (int e : ends) {
    double sum = 0;
    for (int f = 0; f < s.frames; ++f) sum += s.at(f, e).y();
    height[static_cast<std::size_t>(e)] = sum / s.frames;
  }
  auto by_height = [&](int a, int b) {
    const double ha = height[static_cast<std::size_t>(a)];
    const double hb = height[static_cast<std::size_t>(b)];
    return ha != hb ? ha < hb : a < b;
  };
  std::vector<int> sorted = ends;
  std::sort(sorted.begin(), sorted.end(), by_height);
  const int top = sorted.back();
  const int foot_a = sorted.front();
  const int body_root = common_ancestor(sk, top, foot_a);
  const double body = chain_length(sk, top, body_root) + chain_length(sk, foot_a, body_root);
  if (!(body > 0)) return not_humanoid("its highest and lowest chain ends coincide");
  // The other foot: the lowest end on another limb (their chains part far from the foot).
  int foot_b = -1;
  for (std::size_t i = 1; i + 1 < sorted.size() && foot_b < 0; ++i) {
    const int e = sorted[i];
    if (chain_length(sk, foot_a, common_ancestor(sk, e, foot_a)) >= kLimbShare * body) foot_b = e;
  }
  if (foot_b < 0) return not_humanoid("no second low chain end on another limb than the lowest");
  Roles r;
  r.root = common_ancestor(sk, foot_a, foot_b);
  // Forward: the toes' direction (ankle to toe end), averaged in the root's frame.
  auto ankle_of = [&](int foot) {
    int a = foot;
    while (sk.nodes[static_cast<std::size_t>(a)].parent >= 0 && a != r.root &&
           chain_length(sk, foot, a) < kAnkleShare * body) {
      a = sk.nodes[static_cast<std::size_t>(a)].parent;
    }
    return a;
  };
  const int ankle_a = ankle_of(foot_a);
  const int ankle_b = ankle_of(foot_b);
  // Only frames where the foot is near its lowest (the stance: a foot swung
  // back in a run points its toes behind the ankle).
  auto lowest = [&](int foot) {
    double low = s.at(0, foot).y();
    for (int f = 1; f < s.frames; ++f) low = std::min(low, s.at(f, foot).y());
    return low;
  };
  const double low_a = lowest(foot_a);
  const double low_b = lowest(foot_b);
  Eigen::Vector3d local = Eigen::Vector3d::Zero();
  for (int f = 0; f < s.frames; ++f) {
    Eigen::Vector3d toes = Eigen::Vector3d::Zero();
    if (s.at(f, foot_a).y() <= low_a + kStanceShare * body) toes += horizontal(s.at(f, foot_a) - s.at(f, ankle_a));
    if (s.at(f, foot_b).y() <= low_b + kStanceShare * body) toes += horizontal(s.at(f, foot_b) - s.at(f, ankle_b));
    const double n = toes.norm();
    if (n > 1e-9) local += s.rot(f, r.root).transpose() * (toes / n);
  }
  if (local.norm() > 1e-9) {
    local.normalize();
  } else {
    local = Eigen::Vector3d(0, 0, 1);
  }
  for (int k = 0; k < 3; ++k) r.forward_local[k] = local[k];
  // Sides: a limb's side is that of its base (its first node clear of the
  // branch it leaves), as the mean lateral offset from the branch in the
  // root's heading frame: a hand or a foot crossing over keeps its limb's side.
  auto side_of = [&](int n, int branch) {
    double sum = 0;
    for (int f = 0; f < s.frames; ++f) sum += left_of(heading(s, r, f)).dot(s.at(f, n) - s.at(f, branch));
    return sum / s.frames;
  };
  auto base_of = [&](int end, int branch) {
    std::vector<int> chain;  // end .. the branch's child
    for (int n = end; n >= 0 && n != branch; n = sk.nodes[static_cast<std::size_t>(n)].parent) chain.push_back(n);
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      if (chain_length(sk, *it, branch) >= kBaseShare * body) return *it;
    }
    return end;
  };
  const double side_a = side_of(base_of(foot_a, r.root), r.root);
  const double side_b = side_of(base_of(foot_b, r.root), r.root);
  const bool a_left = side_a != side_b ? side_a > side_b : foot_a < foot_b;
  // The upper body: the ends outside both legs, and where their chains part.
  std::vector<int> upper;
  int branch = -1;
  for (int e : ends) {
    if (common_ancestor(sk, e, foot_a) != r.root || common_ancestor(sk, e, foot_b) != r.root) continue;
    upper.push_back(e);
    branch = branch < 0 ? e : common_ancestor(sk, branch, e);
  }
  // The limbs of the upper body (ends that share a base are one limb: the
  // fingers of a hand), ordered by side: the left hand's is the leftmost, the
  // right hand's the rightmost, the head's the one between them (a lean moves
  // them all alike). On each, its longest chain from the branch.
  struct Limb {
    int base;
    double side;
    int end;  // the longest chain
  };
  std::vector<Limb> limbs;
  for (int e : upper) {
    const int base = base_of(e, branch);
    auto it = std::find_if(limbs.begin(), limbs.end(), [&](const Limb& l) { return l.base == base; });
    if (it == limbs.end()) {
      limbs.push_back({base, side_of(base, branch), e});
    } else if (chain_length(sk, e, branch) > chain_length(sk, it->end, branch)) {
      it->end = e;
    }
  }
  if (limbs.size() != 3) {
    return not_humanoid(std::to_string(limbs.size()) + " limbs above the legs, not three (a head and two arms)");
  }
  std::sort(limbs.begin(), limbs.end(),
            [](const Limb& a, const Limb& b) { return a.side != b.side ? a.side < b.side : a.base < b.base; });
  const int head = limbs[1].end;
  const int left_hand = limbs[2].end;
  const int right_hand = limbs[0].end;
  r.height =
      chain_length(sk, head, r.root) + 0.5 * (chain_length(sk, foot_a, r.root) + chain_length(sk, foot_b, r.root));
  if (!(r.height > 0)) return not_humanoid("its chains have no length");
  r.effector = {head, left_hand, right_hand, a_left ? foot_a : foot_b, a_left ? foot_b : foot_a};
  return r;
}

std::int16_t quantise(double v) {
  const double q = std::nearbyint(v);
  return static_cast<std::int16_t>(std::clamp(q, -double{kMaxValue}, double{kMaxValue}));
}

// A position in units, quantised to kStoredStep of them.
std::int16_t quantise_position(double v) {
  const double q = std::clamp(std::nearbyint(v / kStoredStep), -double{kMaxStored}, double{kMaxStored});
  return static_cast<std::int16_t>(q * kStoredStep);
}

}  // namespace

const char* role_name(int role) { return kRoleNames[role]; }

StatusOr<Roles> find_roles(const Clip& clip) { return roles_of(clip, pose_all(clip)); }

StatusOr<Features> compute_features(const Clip& clip) {
  const Posed s = pose_all(clip);
  MOTION_ASSIGN_OR_RETURN(Roles r, roles_of(clip, s));
  Features out;
  out.roles = r;
  out.frames = clip.frames;
  out.frame_time = clip.frame_time;
  out.q.resize(static_cast<std::size_t>(clip.frames) * kPositionValues);
  const double scale = kStepsPerHeight / r.height;
  for (int f = 0; f < clip.frames; ++f) {
    const Eigen::Vector3d fwd = heading(s, r, f);
    const Eigen::Vector3d left = left_of(fwd);
    for (int e = 0; e < kEffectors; ++e) {
      const Eigen::Vector3d d = s.at(f, r.effector[static_cast<std::size_t>(e)]) - s.at(f, r.root);
      std::int16_t* o = out.q.data() + static_cast<std::size_t>(f) * kPositionValues + static_cast<std::size_t>(3 * e);
      o[0] = quantise_position(left.dot(d) * scale);
      o[1] = quantise_position(d.y() * scale);
      o[2] = quantise_position(fwd.dot(d) * scale);
    }
  }
  return out;
}

void expand_features(const std::int16_t* q, int frames, double frame_time, std::int16_t* out) {
  const bool moving = frames > 1 && frame_time > 0 && std::isfinite(frame_time);
  const double per_step = moving ? kVelocitySeconds / frame_time : 0.0;
  const int reach = moving ? static_cast<int>(std::clamp(std::nearbyint(kVelocityReach / frame_time), 1.0, 64.0)) : 1;
  for (int f = 0; f < frames; ++f) {
    const int before = std::max(0, f - reach);
    const int after = std::min(frames - 1, f + reach);
    const double rate = after > before ? per_step / (after - before) : 0.0;
    std::int16_t* o = out + static_cast<std::size_t>(f) * kLanes;
    for (int i = 0; i < kPositionValues; ++i) {
      const auto at = [&](int g) {
        return q[static_cast<std::size_t>(g) * kPositionValues + static_cast<std::size_t>(i)];
      };
      o[i] = at(f);
      o[kPositionValues + i] = quantise((at(after) - at(before)) * rate);
    }
    for (int i = 2 * kPositionValues; i < kLanes; ++i) o[i] = 0;
  }
}

double reported_distance(std::int32_t squared) { return std::sqrt(static_cast<double>(squared)) / kStepsPerHeight; }

}  // namespace motion::sql::pose
