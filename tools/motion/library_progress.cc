#include "library_progress.h"

#include <cstdio>

namespace motion::cli {

ImportProgress::ImportProgress(std::size_t total, bool terminal) : bar_(total, "clips", terminal) {}

std::string ImportProgress::detail() const {
  const double s = bar_.seconds();
  const double mbs = s > 0 ? static_cast<double>(bvh_read_) / 1e6 / s : 0.0;
  const double ratio = stream_stored_ ? static_cast<double>(bvh_stored_) / static_cast<double>(stream_stored_) : 0.0;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f MB/s  ratio %.2f", mbs, ratio);
  return buf;
}

void ImportProgress::update(std::size_t done, std::size_t bvh_read, std::size_t bvh_stored, std::size_t stream_stored) {
  bvh_read_ = bvh_read;
  bvh_stored_ = bvh_stored;
  stream_stored_ = stream_stored;
  bar_.update(done, detail());
}

void ImportProgress::message(const std::string& text) { bar_.message(text); }

void ImportProgress::finish() { bar_.finish(); }

}  // namespace motion::cli
