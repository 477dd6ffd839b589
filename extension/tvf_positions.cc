// motion_positions(m [, from, to [, level [, layer]]]) -> (frame, joint, x, y, z)
//
//   SELECT frame, joint, x, y, z FROM motion_positions(m, 0, 9) WHERE joint = 'Head';
//   SELECT count(*) FROM motion_positions(m, NULL, NULL, 3);   -- frames 0, 8, 16, ...
//   SELECT * FROM motion_positions(m, NULL, NULL, 3, 0);       -- and quality layer 0 only
//
// World positions of every node (joints and End Sites, in skeleton order) by
// forward kinematics, frames from..to (0-based, inclusive). With `level` L the
// stream is decoded at 1/2^L of the frame rate: the rows are frames k x 2^L
// within from..to, numbered as in the full clip. With `layer` Q, a layered
// stream's quality layers 0..Q only (beyond the last: full quality).
#include <vector>

#include "motion/kinematics.h"
#include "table_function.h"

namespace motion::sql {
namespace {

constexpr const char* kName = "motion_positions";

class PositionRows : public TableRows {
 public:
  PositionRows(Skeleton sk, std::vector<Eigen::Vector3d> p, int first, int level)
      : sk_(std::move(sk)), p_(std::move(p)), first_(first), level_(level) {}
  std::int64_t count() const override { return static_cast<std::int64_t>(p_.size()); }
  // level x 2^48 + frame x nodes + node: the rows of two levels differ (frames
  // < 2^31, nodes < 2^17); those of two layers of a level do not (the bits from
  // 53 up are the motion's ordinal, table_function.h).
  std::int64_t rowid(std::int64_t row) const override {
    const std::int64_t nodes = sk_.node_count();
    return (std::int64_t{level_} << 48) + frame(row) * nodes + row % nodes;
  }
  void column(sqlite3_context* ctx, std::int64_t row, int col) const override {
    const std::int64_t nodes = sk_.node_count();
    switch (col) {
      case 0: sqlite3_result_int64(ctx, frame(row)); break;
      case 1: {
        const std::string& name = sk_.nodes[static_cast<std::size_t>(row % nodes)].name;
        sqlite3_result_text(ctx, name.c_str(), static_cast<int>(name.size()), SQLITE_TRANSIENT);
        break;
      }
      default: sqlite3_result_double(ctx, p_[static_cast<std::size_t>(row)][col - 2]); break;
    }
  }

 private:
  std::int64_t frame(std::int64_t row) const { return first_ + (row / sk_.node_count() << level_); }

  Skeleton sk_;
  std::vector<Eigen::Vector3d> p_;  // frame-major
  int first_;
  int level_;
};

StatusOr<std::unique_ptr<TableRows>> fill(const TableArgs& args) {
  MOTION_ASSIGN_OR_RETURN(StreamArg s, table_stream_arg(args, kName));
  int from = 0;
  int to = 0;
  bool empty = false;
  MOTION_RETURN_IF_ERROR(table_frame_range(args, 1, s.info.frames, kName, &from, &to, &empty));
  int level = 0;
  if (args.has(3)) {
    MOTION_ASSIGN_OR_RETURN(level, int_arg(args[3], "motion_positions: level"));
  }
  int layer = kFullQuality;
  if (args.has(4)) {
    MOTION_ASSIGN_OR_RETURN(layer, int_arg(args[4], "motion_positions: layer"));
    if (layer < 0) {
      return Status(ErrorCode::kInvalidArgument,
                    "motion_positions: layer must be 0 or more, not " + std::to_string(layer));
    }
  }
  // Nothing left by the constraints on `frame`, or no frame k x 2^level among
  // those left (a bad level is the codec's to report).
  const bool valid_level = level >= 0 && level <= 30;
  const std::int64_t step = std::int64_t{1} << (valid_level ? level : 0);
  if (empty || (args.narrowed() && valid_level && (from + step - 1) / step * step > to)) {
    return std::unique_ptr<TableRows>(new PositionRows(s.info.skeleton, {}, from, 0));
  }
  MOTION_ASSIGN_OR_RETURN(Clip clip, decode_stream_level(s.bytes.data, s.bytes.size, level, from, to, layer));
  MOTION_ASSIGN_OR_RETURN(std::vector<Eigen::Vector3d> p, world_positions(clip, 0, clip.frames - 1));
  const int stride = 1 << level;
  const int first = (from + stride - 1) / stride * stride;
  return std::unique_ptr<TableRows>(new PositionRows(std::move(clip.skeleton), std::move(p), first, level));
}

const char* const kArgs[] = {"motion", "from_frame", "to_frame", "level", "layer"};

}  // namespace

const TableFunction kPositionsFunction = {
    kName, "frame INTEGER, joint TEXT, x REAL, y REAL, z REAL",    5,    kArgs, 5, 1, "",
    0,     "motion_positions(m [, from, to [, level [, layer]]])", fill, 1};

}  // namespace motion::sql
