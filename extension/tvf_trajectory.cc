// motion_trajectory(m, joint [, from, to]) -> (frame, time, x, y, z)
//
//   SELECT frame, x, y, z FROM motion_trajectory((SELECT m FROM clips WHERE id = 1), 'LeftHand', 0, 119);
//
// The world position of one node (joint or End Site, by name or by
// motion_joints' id) in frames from..to (0-based, inclusive; default the whole
// clip). End-effector tips of an IKBP stream come straight from its tip
// streams; other nodes from forward kinematics of the covering segments only.
// time = frame x frame time, in seconds.
#include <vector>

#include "table_function.h"

namespace motion::sql {
namespace {

constexpr const char* kName = "motion_trajectory";

class TrajectoryRows : public TableRows {
 public:
  TrajectoryRows(std::vector<Eigen::Vector3d> p, int node, int from, double frame_time)
      : p_(std::move(p)), node_(node), from_(from), frame_time_(frame_time) {}
  std::int64_t count() const override { return static_cast<std::int64_t>(p_.size()); }
  // node x 2^31 + frame: the rows of two joints differ.
  std::int64_t rowid(std::int64_t row) const override { return (std::int64_t{node_} << 31) + from_ + row; }
  void column(sqlite3_context* ctx, std::int64_t row, int col) const override {
    const sqlite3_int64 frame = from_ + row;
    switch (col) {
      case 0: sqlite3_result_int64(ctx, frame); break;
      case 1: sqlite3_result_double(ctx, static_cast<double>(frame) * frame_time_); break;
      default: sqlite3_result_double(ctx, p_[static_cast<std::size_t>(row)][col - 2]); break;
    }
  }

 private:
  std::vector<Eigen::Vector3d> p_;
  int node_;
  int from_;
  double frame_time_;
};

StatusOr<std::unique_ptr<TableRows>> fill(const TableArgs& args) {
  MOTION_ASSIGN_OR_RETURN(StreamArg s, table_stream_arg(args, kName));
  if (!args.has(1)) return Status(ErrorCode::kInvalidArgument, std::string(kName) + ": joint must not be NULL");
  MOTION_ASSIGN_OR_RETURN(int node, joint_arg(args[1], s.info.skeleton, kName));
  int from = 0;
  int to = 0;
  bool empty = false;
  MOTION_RETURN_IF_ERROR(table_frame_range(args, 2, s.info.frames, kName, &from, &to, &empty));
  if (empty) return std::unique_ptr<TableRows>(new TrajectoryRows({}, node, from, s.info.frame_time));
  MOTION_ASSIGN_OR_RETURN(std::vector<Eigen::Vector3d> p,
                          decode_trajectory(s.bytes.data, s.bytes.size, node, from, to));
  return std::unique_ptr<TableRows>(new TrajectoryRows(std::move(p), node, from, s.info.frame_time));
}

const char* const kArgs[] = {"motion", "joint", "from_frame", "to_frame"};

}  // namespace

const TableFunction kTrajectoryFunction = {
    kName, "frame INTEGER, time REAL, x REAL, y REAL, z REAL", 5,    kArgs, 4, 2, "",
    0,     "motion_trajectory(m, joint [, from, to])",         fill, 2};

}  // namespace motion::sql
