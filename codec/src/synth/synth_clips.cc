// Procedural clips on a built-in humanoid: walk, dance (spin), kick.
#include <cmath>
#include <numbers>

#include "motion/synth.h"

namespace motion {
namespace {

struct Bone {
  const char* name;
  const char* parent;  // nullptr for the root
  double x, y, z;      // OFFSET (centimetres, Y up, Z forward, T-pose)
  bool end_site;       // an End Site of `parent` (name unused)
};

// A CMU-like humanoid: zero-length hip, neck and hand joints.
constexpr Bone kCmuBones[] = {
    {"Hips", nullptr, 0, 0, 0, false},
    {"LHipJoint", "Hips", 0, 0, 0, false},
    {"LeftUpLeg", "LHipJoint", 9, -6, 1, false},
    {"LeftLeg", "LeftUpLeg", 0, -42, 0, false},
    {"LeftFoot", "LeftLeg", 0, -41, 0, false},
    {"LeftToeBase", "LeftFoot", 0, -6, 12, false},
    {"", "LeftToeBase", 0, 0, 6, true},
    {"RHipJoint", "Hips", 0, 0, 0, false},
    {"RightUpLeg", "RHipJoint", -9, -6, 1, false},
    {"RightLeg", "RightUpLeg", 0, -42, 0, false},
    {"RightFoot", "RightLeg", 0, -41, 0, false},
    {"RightToeBase", "RightFoot", 0, -6, 12, false},
    {"", "RightToeBase", 0, 0, 6, true},
    {"LowerBack", "Hips", 0, 0, 0, false},
    {"Spine", "LowerBack", 0, 11, -1, false},
    {"Spine1", "Spine", 0, 12, 0, false},
    {"Neck", "Spine1", 0, 0, 0, false},
    {"Neck1", "Neck", 0, 16, 1, false},
    {"Head", "Neck1", 0, 8, 1, false},
    {"", "Head", 0, 12, 0, true},
    {"LeftShoulder", "Spine1", 0, 0, 0, false},
    {"LeftArm", "LeftShoulder", 17, 13, -1, false},
    {"LeftForeArm", "LeftArm", 28, 0, 0, false},
    {"LeftHand", "LeftForeArm", 25, 0, 0, false},
    {"LeftFingerBase", "LeftHand", 0, 0, 0, false},
    {"", "LeftFingerBase", 8, 0, 0, true},
    {"RightShoulder", "Spine1", 0, 0, 0, false},
    {"RightArm", "RightShoulder", -17, 13, -1, false},
    {"RightForeArm", "RightArm", -28, 0, 0, false},
    {"RightHand", "RightForeArm", -25, 0, 0, false},
    {"RightFingerBase", "RightHand", 0, 0, 0, false},
    {"", "RightFingerBase", -8, 0, 0, true},
};

// A Bandai-like humanoid: a joint_Root above the hips, End Sites at 0 0 0.
constexpr Bone kBandaiBones[] = {
    {"joint_Root", nullptr, 0, 0, 0, false},
    {"Hips", "joint_Root", 0, 92, 0, false},
    {"Spine", "Hips", 0, 12, -1, false},
    {"Chest", "Spine", 0, 14, 0, false},
    {"Neck", "Chest", 0, 22, 1, false},
    {"Head", "Neck", 0, 9, 1, false},
    {"", "Head", 0, 0, 0, true},
    {"Shoulder_L", "Chest", 4, 18, -1, false},
    {"UpperArm_L", "Shoulder_L", 13, 0, 0, false},
    {"LowerArm_L", "UpperArm_L", 28, 0, 0, false},
    {"Hand_L", "LowerArm_L", 25, 0, 0, false},
    {"", "Hand_L", 0, 0, 0, true},
    {"Shoulder_R", "Chest", -4, 18, -1, false},
    {"UpperArm_R", "Shoulder_R", -13, 0, 0, false},
    {"LowerArm_R", "UpperArm_R", -28, 0, 0, false},
    {"Hand_R", "LowerArm_R", -25, 0, 0, false},
    {"", "Hand_R", 0, 0, 0, true},
    {"UpperLeg_L", "Hips", 9, -6, 0, false},
    {"LowerLeg_L", "UpperLeg_L", 0, -42, 0, false},
    {"Foot_L", "LowerLeg_L", 0, -41, 0, false},
    {"Toes_L", "Foot_L", 0, -6, 13, false},
    {"", "Toes_L", 0, 0, 0, true},
    {"UpperLeg_R", "Hips", -9, -6, 0, false},
    {"LowerLeg_R", "UpperLeg_R", 0, -42, 0, false},
    {"Foot_R", "LowerLeg_R", 0, -41, 0, false},
    {"Toes_R", "Foot_R", 0, -6, 13, false},
    {"", "Toes_R", 0, 0, 0, true},
};

// The role of a joint in the procedural motion.
enum class Role {
  kRoot,
  kHips,
  kSpine,
  kNeck,
  kUpperLegL,
  kUpperLegR,
  kKneeL,
  kKneeR,
  kFootL,
  kFootR,
  kUpperArmL,
  kUpperArmR,
  kElbowL,
  kElbowR,
  kOther
};

Role role_of(const std::string& n) {
  struct Entry {
    const char* name;
    Role role;
  };
  static const Entry kRoles[] = {
      {"Hips", Role::kHips},
      {"Spine", Role::kSpine},
      {"Chest", Role::kSpine},
      {"Spine1", Role::kSpine},
      {"Neck1", Role::kNeck},
      {"Neck", Role::kNeck},
      {"LeftUpLeg", Role::kUpperLegL},
      {"UpperLeg_L", Role::kUpperLegL},
      {"RightUpLeg", Role::kUpperLegR},
      {"UpperLeg_R", Role::kUpperLegR},
      {"LeftLeg", Role::kKneeL},
      {"LowerLeg_L", Role::kKneeL},
      {"RightLeg", Role::kKneeR},
      {"LowerLeg_R", Role::kKneeR},
      {"LeftFoot", Role::kFootL},
      {"Foot_L", Role::kFootL},
      {"RightFoot", Role::kFootR},
      {"Foot_R", Role::kFootR},
      {"LeftArm", Role::kUpperArmL},
      {"UpperArm_L", Role::kUpperArmL},
      {"RightArm", Role::kUpperArmR},
      {"UpperArm_R", Role::kUpperArmR},
      {"LeftForeArm", Role::kElbowL},
      {"LowerArm_L", Role::kElbowL},
      {"RightForeArm", Role::kElbowR},
      {"LowerArm_R", Role::kElbowR},
  };
  for (const Entry& e : kRoles) {
    if (n == e.name) return e.role;
  }
  return Role::kOther;
}

// Rounds to 1e-6 so the printed clip is short and platform-independent.
double round6(double v) {
  double r = std::round(v * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;
}

// Pose of one frame: root translation and per-joint angles about X, Y, Z (degrees).
struct Pose {
  double tx = 0, ty = 0, tz = 0;
  double angle[3] = {0, 0, 0};
};

double smooth_bump(double t, double start, double end) {
  if (t <= start || t >= end) return 0.0;
  double u = (t - start) / (end - start);
  return 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * u);
}

Pose pose_for(SynthAction action, Role role, double t, double hip_height) {
  const double pi = std::numbers::pi;
  Pose p;
  double* a = p.angle;
  switch (action) {
    case SynthAction::kWalk: {
      const double ph = 2.0 * pi * t / 1.1;  // 1.1 s per stride
      switch (role) {
        case Role::kRoot:
          p.tz = 120.0 * t;
          p.ty = hip_height + 1.5 * std::cos(2 * ph);
          p.tx = 2.0 * std::sin(ph);
          a[1] = 6.0 * std::sin(ph);
          a[2] = 2.0 * std::sin(ph);
          break;
        case Role::kSpine:
          a[1] = -4.0 * std::sin(ph);
          a[0] = 3.0;
          break;
        case Role::kNeck: a[1] = 2.0 * std::sin(ph); break;
        case Role::kUpperLegL: a[0] = -25.0 * std::sin(ph); break;
        case Role::kUpperLegR: a[0] = 25.0 * std::sin(ph); break;
        case Role::kKneeL: a[0] = 30.0 * (1.0 + std::sin(ph + 1.2)); break;
        case Role::kKneeR: a[0] = 30.0 * (1.0 + std::sin(ph + 1.2 + pi)); break;
        case Role::kFootL: a[0] = -10.0 * std::sin(ph + 0.6); break;
        case Role::kFootR: a[0] = 10.0 * std::sin(ph + 0.6); break;
        case Role::kUpperArmL:
          a[2] = -72.0;
          a[1] = 20.0 * std::sin(ph);
          break;
        case Role::kUpperArmR:
          a[2] = 72.0;
          a[1] = 20.0 * std::sin(ph);
          break;
        case Role::kElbowL: a[1] = 15.0 + 10.0 * std::sin(ph); break;
        case Role::kElbowR: a[1] = -15.0 + 10.0 * std::sin(ph); break;
        default: break;
      }
      break;
    }
    case SynthAction::kDance: {
      const double spin = 360.0 * t / 2.5;  // one turn per 2.5 s
      const double ph = 2.0 * pi * t / 1.25;
      switch (role) {
        case Role::kRoot:
          p.ty = hip_height - 6.0 * (1.0 - std::cos(ph));
          a[1] = spin;
          break;
        case Role::kSpine: a[2] = 5.0 * std::sin(ph); break;
        case Role::kUpperLegL:
          a[0] = -20.0 * (1.0 - std::cos(ph));
          a[2] = -10.0;
          break;
        case Role::kUpperLegR:
          a[0] = -20.0 * (1.0 - std::cos(ph));
          a[2] = 10.0;
          break;
        case Role::kKneeL:
        case Role::kKneeR: a[0] = 40.0 * (1.0 - std::cos(ph)); break;
        case Role::kUpperArmL: a[2] = 170.0 + 9.0 * std::sin(ph); break;  // overhead: near 180
        case Role::kUpperArmR: a[2] = -170.0 - 9.0 * std::sin(ph); break;
        case Role::kElbowL: a[2] = 10.0 * std::sin(ph); break;
        case Role::kElbowR: a[2] = -10.0 * std::sin(ph); break;
        default: break;
      }
      break;
    }
    case SynthAction::kKick: {
      const double k = smooth_bump(t, 0.6, 1.6);
      const double ph = 2.0 * pi * t;
      switch (role) {
        case Role::kRoot:
          p.ty = hip_height - 3.0 * k;
          a[0] = 10.0 * k;
          a[1] = 1.0 * std::sin(ph);
          break;
        case Role::kSpine: a[0] = 8.0 * k; break;
        case Role::kUpperLegR: a[0] = -95.0 * k; break;
        case Role::kKneeR: a[0] = 70.0 * smooth_bump(t, 0.6, 1.1) + 20.0 * k; break;
        case Role::kFootR: a[0] = 30.0 * k; break;
        case Role::kKneeL: a[0] = 10.0 * k; break;
        case Role::kUpperArmL:
          a[2] = -60.0 + 20.0 * k;
          a[0] = -30.0 * k;
          break;
        case Role::kUpperArmR:
          a[2] = 60.0 - 20.0 * k;
          a[0] = 30.0 * k;
          break;
        case Role::kElbowL: a[1] = 40.0 * k; break;
        case Role::kElbowR: a[1] = -40.0 * k; break;
        default: break;
      }
      break;
    }
  }
  return p;
}

Skeleton build_skeleton(SynthStyle style) {
  Skeleton sk;
  const Bone* bones = style == SynthStyle::kCmu ? kCmuBones : kBandaiBones;
  const std::size_t count = style == SynthStyle::kCmu ? std::size(kCmuBones) : std::size(kBandaiBones);
  const std::vector<Channel> pos_zxy = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                                        Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  const std::vector<Channel> pos_zyx = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                                        Channel::kZrotation, Channel::kYrotation, Channel::kXrotation};
  const std::vector<Channel> rot_zyx = {Channel::kZrotation, Channel::kYrotation, Channel::kXrotation};
  for (std::size_t i = 0; i < count; ++i) {
    const Bone& b = bones[i];
    Node n;
    n.parent = b.parent ? sk.find(b.parent) : -1;
    n.offset = Eigen::Vector3d(b.x, b.y, b.z);
    n.is_end_site = b.end_site;
    n.name = b.end_site ? std::string(b.parent) + "_end" : b.name;
    if (!b.end_site) {
      if (style == SynthStyle::kBandai) {
        n.channels = pos_zxy;
      } else {
        n.channels = n.parent < 0 ? pos_zyx : rot_zyx;
      }
    }
    sk.nodes.push_back(std::move(n));
  }
  sk.finalize();
  return sk;
}

}  // namespace

Clip synth_clip(SynthStyle style, SynthAction action, int frames) {
  Clip clip;
  clip.skeleton = build_skeleton(style);
  clip.frame_time = style == SynthStyle::kCmu ? 1.0 / 120.0 : 1.0 / 30.0;
  clip.position_rule = style == SynthStyle::kBandai ? PositionRule::kReplace : PositionRule::kAdd;
  clip.frames = frames < 1 ? 1 : frames;
  const Skeleton& sk = clip.skeleton;
  clip.values.assign(static_cast<std::size_t>(clip.frames) * static_cast<std::size_t>(sk.channel_count()), 0.0);
  const double hip_height = 91.0;
  for (int f = 0; f < clip.frames; ++f) {
    const double t = static_cast<double>(f) * clip.frame_time;
    double* row = clip.frame(f);
    for (const Node& n : sk.nodes) {
      if (n.is_end_site) continue;
      Role role = n.parent < 0 ? Role::kRoot : role_of(n.name);
      // Bandai keeps the hips' motion on the Hips joint; the root stays put.
      if (style == SynthStyle::kBandai) {
        if (role == Role::kRoot) role = Role::kOther;
        else if (role == Role::kHips) role = Role::kRoot;
      }
      Pose p = pose_for(action, role, t, hip_height);
      for (std::size_t c = 0; c < n.channels.size(); ++c) {
        Channel ch = n.channels[c];
        double v;
        if (is_position(ch)) {
          const double root_t[3] = {p.tx, p.ty, p.tz};
          if (role == Role::kRoot) {
            v = root_t[channel_axis(ch)];
          } else {
            v = n.offset[channel_axis(ch)];  // repeat OFFSET, as Bandai's exporter does
          }
        } else {
          v = p.angle[channel_axis(ch)];
        }
        row[n.first_channel + static_cast<int>(c)] = round6(v);
      }
    }
  }
  return clip;
}

std::vector<SynthClip> builtin_clips() {
  std::vector<SynthClip> clips;
  clips.push_back({"walk_cmu", synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 480)});
  clips.push_back({"walk_bandai", synth_clip(SynthStyle::kBandai, SynthAction::kWalk, 120)});
  clips.push_back({"dance_bandai", synth_clip(SynthStyle::kBandai, SynthAction::kDance, 300)});
  clips.push_back({"kick_bandai", synth_clip(SynthStyle::kBandai, SynthAction::kKick, 66)});
  return clips;
}

}  // namespace motion
