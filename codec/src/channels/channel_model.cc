#include "channels/channel_model.h"

#include <cmath>

#include "motion/converted_angles.h"
#include "motion/kinematics.h"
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
    for (int k = 0; k < 3; ++k)
      setup->triple_of[static_cast<std::size_t>(t.channel[k])] = static_cast<int>(setup->triples.size());
    setup->triples.push_back(t);
  }
}

std::int64_t scaled_prediction(double v, int k) { return exception_history_value(v, k); }

void TriplePredictors::begin(const ChannelSetup& setup, const double* rows, int f, int stride,
                             const std::vector<bool>& wanted) {
  const double* r1 = rows + static_cast<std::size_t>(f - 1) * stride;
  const double* r2 = rows + static_cast<std::size_t>(f - 2) * stride;
  const std::size_t n = setup.triples.size();
  predictors_.resize(n);
  last_.resize(n);
  last_row_.resize(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    predictors_[i].reset();
    if (!wanted[i]) continue;
    const RotationTriple& t = setup.triples[i];
    double e1[3];
    double e2[3];
    for (int k = 0; k < 3; ++k) {
      e1[k] = r1[t.channel[k]];
      e2[k] = r2[t.channel[k]];
    }
    const Eigen::Matrix3d m2 = last_row_[i] == f - 2 ? last_[i] : RotationPredictor::matrix(t, e2);
    last_[i] = RotationPredictor::matrix(t, e1);
    last_row_[i] = f - 1;
    predictors_[i].emplace(t, last_[i], m2, e1, e2);
  }
}

double TriplePredictors::prediction(const ChannelSetup& setup, int c, const double* row) const {
  const int ti = setup.triple_of[static_cast<std::size_t>(c)];
  const RotationTriple& t = setup.triples[static_cast<std::size_t>(ti)];
  const double decoded[3] = {row[t.channel[0]], row[t.channel[1]], 0.0};
  int k = 0;
  while (t.channel[k] != c) ++k;
  return predictors_[static_cast<std::size_t>(ti)]->predict(k, decoded);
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
