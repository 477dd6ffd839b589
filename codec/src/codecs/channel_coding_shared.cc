#include "codecs/channel_coding_shared.h"

#include <bit>
#include <cmath>

#include "motion/converted_angles.h"
#include "motion/kinematics.h"
#include "stream/crc32c.h"

#include "quant/decimal.h"

namespace motion::codecs {

std::vector<int> channel_classes(const Skeleton& sk) {
  std::vector<int> classes(static_cast<std::size_t>(sk.channel_count()));
  for (const Node& n : sk.nodes) {
    for (std::size_t i = 0; i < n.channels.size(); ++i) {
      int cls = is_rotation(n.channels[i]) ? kRotation : (n.parent < 0 ? kRootPosition : kPosition);
      classes[static_cast<std::size_t>(n.first_channel) + i] = cls;
    }
  }
  return classes;
}

void describe_channels(const Skeleton& sk, ChannelSetup* setup) {
  setup->classes = channel_classes(sk);
  setup->triple_of.assign(setup->classes.size(), -1);
  setup->triples.clear();
  for (const Node& n : sk.nodes) {
    RotationTriple t;
    int count = 0;
    bool seen[3] = {false, false, false};
    bool distinct = true;
    for (std::size_t i = 0; i < n.channels.size(); ++i) {
      if (!is_rotation(n.channels[i])) continue;
      const int axis = channel_axis(n.channels[i]);
      if (count < 3) {
        t.channel[count] = n.first_channel + static_cast<int>(i);
        t.axes[count] = axis;
      }
      distinct = distinct && !seen[axis];
      seen[axis] = true;
      ++count;
    }
    if (count != 3 || !distinct) continue;
    for (int k = 0; k < 3; ++k) setup->triple_of[static_cast<std::size_t>(t.channel[k])] = static_cast<int>(setup->triples.size());
    setup->triples.push_back(t);
  }
}

std::int64_t scaled_prediction(double v, int k) { return exception_history_value(v, k); }

namespace {

Eigen::Vector3d unit(int axis) { return Eigen::Vector3d::Unit(axis); }

// The angle (degrees) of the rotation about `axis` that takes `from` closest to `to`.
double angle_about(int axis, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Vector3d a = unit(axis);
  const Eigen::Vector3d f = from - a * a.dot(from);
  const Eigen::Vector3d t = to - a * a.dot(to);
  return std::atan2(a.dot(f.cross(t)), f.dot(t)) * (180.0 / 3.14159265358979323846);
}

double unwrap_near(double v, double near) { return v + 360.0 * std::round((near - v) / 360.0); }

}  // namespace

RotationPredictor::RotationPredictor(const RotationTriple& t, const double* e1, const double* e2) : triple_(t) {
  Eigen::Matrix3d r1 = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d r2 = Eigen::Matrix3d::Identity();
  for (int k = 0; k < 3; ++k) {
    r1 = r1 * axis_rotation(t.axes[k], e1[k]);
    r2 = r2 * axis_rotation(t.axes[k], e2[k]);
    near_[k] = 2.0 * e1[k] - e2[k];
  }
  target_ = r1 * r2.transpose() * r1;
}

double RotationPredictor::predict(int k, const double* decoded) const {
  const int* axes = triple_.axes;
  if (k == 0) return euler_from_matrix(target_, axes, near_)[0];
  // M = R0(a0)^T R^ = R1(a1) R2(a2): axis 2 is fixed by R2, so R1 takes e2 to M e2.
  const Eigen::Matrix3d m = axis_rotation(axes[0], decoded[0]).transpose() * target_;
  if (k == 1) return unwrap_near(angle_about(axes[1], unit(axes[2]), m * unit(axes[2])), near_[1]);
  // N = R1(a1)^T M = R2(a2): R2 takes the next axis to N times it.
  const Eigen::Matrix3d n = axis_rotation(axes[1], decoded[1]).transpose() * m;
  const int other = (axes[2] + 1) % 3;
  return unwrap_near(angle_about(axes[2], unit(other), n * unit(other)), near_[2]);
}

void begin_triples(const ChannelSetup& setup, const double* rows, int f, int stride, const std::vector<bool>& wanted,
                   std::vector<std::optional<RotationPredictor>>* out) {
  const double* r1 = rows + static_cast<std::size_t>(f - 1) * stride;
  const double* r2 = rows + static_cast<std::size_t>(f - 2) * stride;
  out->clear();
  out->resize(setup.triples.size());
  for (std::size_t i = 0; i < setup.triples.size(); ++i) {
    if (!wanted[i]) continue;
    const RotationTriple& t = setup.triples[i];
    double e1[3];
    double e2[3];
    for (int k = 0; k < 3; ++k) {
      e1[k] = r1[t.channel[k]];
      e2[k] = r2[t.channel[k]];
    }
    (*out)[i].emplace(t, e1, e2);
  }
}

double triple_prediction(const ChannelSetup& setup, const std::vector<std::optional<RotationPredictor>>& predictors,
                         int c, const double* row) {
  const int ti = setup.triple_of[static_cast<std::size_t>(c)];
  const RotationTriple& t = setup.triples[static_cast<std::size_t>(ti)];
  const double decoded[3] = {row[t.channel[0]], row[t.channel[1]], 0.0};
  int k = 0;
  while (t.channel[k] != c) ++k;
  return predictors[static_cast<std::size_t>(ti)]->predict(k, decoded);
}

std::uint32_t values_checksum(const double* rows, int frames, int channels, int stride, std::uint32_t crc) {
  std::uint8_t buf[8];
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < channels; ++c) {
      const std::uint64_t bits = std::bit_cast<std::uint64_t>(rows[static_cast<std::size_t>(f) * stride + c]);
      for (int i = 0; i < 8; ++i) buf[i] = static_cast<std::uint8_t>(bits >> (8 * i));
      crc = stream::crc32c(buf, 8, crc);
    }
  }
  return crc;
}

std::vector<std::uint8_t> with_checksum(std::uint32_t crc, const std::vector<std::uint8_t>& coded) {
  std::vector<std::uint8_t> out;
  out.reserve(coded.size() + 4);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(crc >> (8 * i)));
  out.insert(out.end(), coded.begin(), coded.end());
  return out;
}

std::uint32_t chunk_checksum(const std::uint8_t* data) {
  return static_cast<std::uint32_t>(data[0]) | (static_cast<std::uint32_t>(data[1]) << 8) |
         (static_cast<std::uint32_t>(data[2]) << 16) | (static_cast<std::uint32_t>(data[3]) << 24);
}

std::int64_t exception_history_value(double v, int scale) {
  if (!std::isfinite(v)) return 0;
  const double x = v * quant::pow10_exact(scale);
  if (!(std::fabs(x) < 2.8e17)) return 0;  // below 2^58, like rescale()
  return std::llround(x);
}

std::int64_t predict_at(const History& h, int k, int order) {
  std::int64_t n[3];
  for (int i = 0; i < h.have; ++i) n[i] = h.k[i] == k ? h.n[i] : quant::rescale(h.n[i], h.k[i], k);
  return predict_polynomial(n, h.have, order);
}

}  // namespace motion::codecs
