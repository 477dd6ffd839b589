// Skeleton bookkeeping: children, channel layout, lookups, chains.
#include "motion/skeleton.h"

namespace motion {

const char* channel_name(Channel c) {
  switch (c) {
    case Channel::kXposition: return "Xposition";
    case Channel::kYposition: return "Yposition";
    case Channel::kZposition: return "Zposition";
    case Channel::kXrotation: return "Xrotation";
    case Channel::kYrotation: return "Yrotation";
    case Channel::kZrotation: return "Zrotation";
  }
  return "?";
}

const char* position_rule_name(PositionRule r) { return r == PositionRule::kReplace ? "replace" : "add"; }

void Skeleton::finalize() {
  int channel = 0;
  for (Node& n : nodes) n.children.clear();
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    Node& n = nodes[i];
    n.first_channel = channel;
    channel += static_cast<int>(n.channels.size());
    if (n.parent >= 0) nodes[static_cast<std::size_t>(n.parent)].children.push_back(static_cast<int>(i));
  }
  channel_count_ = channel;
}

int Skeleton::joint_count() const {
  int count = 0;
  for (const Node& n : nodes) count += n.is_end_site ? 0 : 1;
  return count;
}

int Skeleton::find(const std::string& name) const {
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> Skeleton::roots() const {
  std::vector<int> r;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].parent < 0) r.push_back(static_cast<int>(i));
  }
  return r;
}

std::vector<int> Skeleton::end_effectors() const {
  std::vector<int> r;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Node& n = nodes[i];
    if (n.is_end_site) continue;
    bool only_sites = true;
    for (int c : n.children) only_sites = only_sites && nodes[static_cast<std::size_t>(c)].is_end_site;
    if (only_sites) r.push_back(static_cast<int>(i));
  }
  return r;
}

std::vector<int> Skeleton::chain_to(int node) const {
  std::vector<int> chain;
  for (int n = node; n >= 0; n = nodes[static_cast<std::size_t>(n)].parent) chain.push_back(n);
  return {chain.rbegin(), chain.rend()};
}

bool Skeleton::same_as(const Skeleton& other) const {
  if (nodes.size() != other.nodes.size()) return false;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Node& a = nodes[i];
    const Node& b = other.nodes[i];
    if (a.name != b.name || a.parent != b.parent || a.is_end_site != b.is_end_site || a.channels != b.channels)
      return false;
    for (int k = 0; k < 3; ++k) {
      if (a.offset[k] != b.offset[k]) return false;
    }
  }
  return true;
}

}  // namespace motion
