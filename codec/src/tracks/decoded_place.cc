#include "tracks/decoded_place.h"

#include "motion/kinematics.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

}  // namespace

namespace {

// A frame row holding only the frame's decoded position channels.
std::vector<double> position_row(const TrackModel& m, const ConvertedClip& decoded, int f) {
  std::vector<double> row(at(m.skeleton.channel_count()), 0.0);
  for (std::size_t p = 0; p < m.position_channels.size(); ++p) {
    row[at(m.position_channels[p])] = decoded.positions[at(f) * m.position_channels.size() + p];
  }
  return row;
}

}  // namespace

Eigen::Vector3d decoded_translation(const TrackModel& m, const ConvertedClip& decoded, int f, int node) {
  return local_translation(m.skeleton.nodes[at(node)], position_row(m, decoded, f).data(), m.rule);
}

DecodedPlace decoded_place(const TrackModel& m, const ConvertedClip& decoded, int f, int node, PlaceCache* cache) {
  const Skeleton& sk = m.skeleton;
  if (cache && cache->frame != f) cache = nullptr;
  const std::vector<double> own_row = cache ? std::vector<double>() : position_row(m, decoded, f);
  const double* row = cache ? cache->row.data() : own_row.data();
  const std::vector<int>& chain = m.chains[at(node)];
  DecodedPlace place;
  Eigen::Matrix3d w = Eigen::Matrix3d::Identity();
  std::size_t start = 0;
  for (std::size_t i = chain.size() - 1; cache && i-- > 0;) {
    if (!cache->known[at(chain[i])]) continue;
    place.position = cache->position[at(chain[i])];
    w = cache->rotation[at(chain[i])];
    start = i + 1;
    break;
  }
  for (std::size_t i = start; i < chain.size(); ++i) {
    const Node& n = sk.nodes[at(chain[i])];
    const Eigen::Vector3d t = local_translation(n, row, m.rule);
    place.position = i == 0 ? t : Eigen::Vector3d(place.position + w * t);
    if (i + 1 == chain.size()) break;
    const int j = m.joint_of_node[at(chain[i])];
    if (j >= 0) w = rebuild_joint_rotation(n, m.layout.joints[at(j)], w, decoded.at(f, j));
    if (cache && j >= 0 && cache->final_joint[at(j)]) {
      cache->known[at(chain[i])] = 1;
      cache->position[at(chain[i])] = place.position;
      cache->rotation[at(chain[i])] = w;
    }
  }
  place.parent_rotation = w;
  return place;
}

void begin_places(const TrackModel& m, const ConvertedClip& decoded, int f, PlaceCache* cache) {
  const std::size_t nodes = at(m.skeleton.node_count());
  cache->frame = f;
  cache->row = position_row(m, decoded, f);
  cache->known.assign(nodes, 0);
  cache->position.resize(nodes);
  cache->rotation.resize(nodes);
  cache->final_joint.assign(m.layout.joints.size(), 0);
  for (std::size_t j = 0; j < m.last_track.size(); ++j) cache->final_joint[j] = m.last_track[j] < 0 ? 1 : 0;
}

}  // namespace motion::codecs
