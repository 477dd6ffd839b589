// motion_channels(m [, from, to]) -> (frame, joint, channel, value)
//
//   SELECT frame, value FROM motion_channels(m, 0, 99) WHERE joint = 'Hips' AND channel = 'Yposition';
//
// The decoded channel values as stored (degrees, file units), one row per
// frame and channel, frames from..to (0-based, inclusive), channels in BVH
// order. joint is the node's name, channel "Xposition" ... "Zrotation".
#include <utility>
#include <vector>

#include "table_function.h"

namespace motion::sql {
namespace {

constexpr const char* kName = "motion_channels";

class ChannelRows : public TableRows {
 public:
  ChannelRows(Clip clip, int from) : clip_(std::move(clip)), from_(from) {
    for (const Node& n : clip_.skeleton.nodes) {
      for (Channel c : n.channels) layout_.emplace_back(&n, c);
    }
  }
  std::int64_t count() const override { return static_cast<std::int64_t>(clip_.values.size()); }
  std::int64_t rowid(std::int64_t row) const override {  // frame x channels + channel
    return from_ * static_cast<std::int64_t>(layout_.size()) + row;
  }
  void column(sqlite3_context* ctx, std::int64_t row, int col) const override {
    const std::int64_t channels = clip_.channel_count();
    const auto& [node, channel] = layout_[static_cast<std::size_t>(row % channels)];
    switch (col) {
      case 0: sqlite3_result_int64(ctx, from_ + row / channels); break;
      case 1:
        sqlite3_result_text(ctx, node->name.c_str(), static_cast<int>(node->name.size()), SQLITE_TRANSIENT);
        break;
      case 2: sqlite3_result_text(ctx, channel_name(channel), -1, SQLITE_STATIC); break;
      default: sqlite3_result_double(ctx, clip_.values[static_cast<std::size_t>(row)]); break;
    }
  }

 private:
  Clip clip_;
  int from_;
  std::vector<std::pair<const Node*, Channel>> layout_;  // per channel of a frame row
};

StatusOr<std::unique_ptr<TableRows>> fill(const TableArgs& args) {
  MOTION_ASSIGN_OR_RETURN(StreamArg s, table_stream_arg(args, kName));
  int from = 0;
  int to = 0;
  bool empty = false;
  MOTION_RETURN_IF_ERROR(table_frame_range(args, 1, s.info.frames, kName, &from, &to, &empty));
  if (empty) return std::unique_ptr<TableRows>(new ChannelRows(Clip(), from));
  MOTION_ASSIGN_OR_RETURN(Clip clip, decode_stream_range(s.bytes.data, s.bytes.size, from, to));
  return std::unique_ptr<TableRows>(new ChannelRows(std::move(clip), from));
}

const char* const kArgs[] = {"motion", "from_frame", "to_frame"};

}  // namespace

const TableFunction kChannelsFunction = {kName,
                                         "frame INTEGER, joint TEXT, channel TEXT, value REAL",
                                         4,
                                         kArgs,
                                         3,
                                         1,
                                         "",
                                         0,
                                         "motion_channels(m [, from, to])",
                                         fill,
                                         1};

}  // namespace motion::sql
