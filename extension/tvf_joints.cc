// motion_joints(m) -> (id, name, parent, is_end_effector, offset_x, offset_y, offset_z, channels)
//
//   SELECT id, name FROM motion_joints(m) WHERE is_end_effector;
//   SELECT name FROM motion_joints(m) WHERE is_end_site;   -- the hidden column
//
// The skeleton from the stream header alone (no frame is decoded): one row per
// node in file order, parents before children. id is the node index (what
// motion_trajectory takes as joint); parent the parent's id, NULL for a root;
// is_end_effector 1 for joints all of whose children are End Sites (or that
// have none); channels the channel names separated by spaces ("" for End
// Sites). The hidden column is_end_site is 1 for End Sites (named "<parent>_end").
#include <algorithm>
#include <string>
#include <vector>

#include "table_function.h"

namespace motion::sql {
namespace {

constexpr const char* kName = "motion_joints";

class JointRows : public TableRows {
 public:
  explicit JointRows(Skeleton sk) : sk_(std::move(sk)), end_effector_(sk_.nodes.size(), false) {
    for (int e : sk_.end_effectors()) end_effector_[static_cast<std::size_t>(e)] = true;
    for (const Node& n : sk_.nodes) {
      std::string names;
      for (Channel c : n.channels) names += (names.empty() ? "" : " ") + std::string(channel_name(c));
      channels_.push_back(std::move(names));
    }
  }
  std::int64_t count() const override { return sk_.node_count(); }
  void column(sqlite3_context* ctx, std::int64_t row, int col) const override {
    const std::size_t i = static_cast<std::size_t>(row);
    const Node& n = sk_.nodes[i];
    switch (col) {
      case 0: sqlite3_result_int64(ctx, row); break;
      case 1: sqlite3_result_text(ctx, n.name.c_str(), static_cast<int>(n.name.size()), SQLITE_TRANSIENT); break;
      case 2:
        if (n.parent >= 0) sqlite3_result_int(ctx, n.parent);
        break;
      case 3: sqlite3_result_int(ctx, end_effector_[i] ? 1 : 0); break;
      case 4:
      case 5:
      case 6: sqlite3_result_double(ctx, n.offset[col - 4]); break;
      case 7:
        sqlite3_result_text(ctx, channels_[i].c_str(), static_cast<int>(channels_[i].size()), SQLITE_TRANSIENT);
        break;
      default: sqlite3_result_int(ctx, n.is_end_site ? 1 : 0); break;
    }
  }

 private:
  Skeleton sk_;
  std::vector<bool> end_effector_;
  std::vector<std::string> channels_;
};

StatusOr<std::unique_ptr<TableRows>> fill(const TableArgs& args) {
  MOTION_ASSIGN_OR_RETURN(StreamArg s, table_stream_arg(args, kName));
  return std::unique_ptr<TableRows>(new JointRows(std::move(s.info.skeleton)));
}

const char* const kArgs[] = {"motion"};

}  // namespace

const TableFunction kJointsFunction = {
    kName,
    "id INTEGER, name TEXT, parent INTEGER, is_end_effector INTEGER, offset_x REAL, offset_y REAL, offset_z REAL, "
    "channels TEXT",
    8,
    kArgs,
    1,
    1,
    "is_end_site INTEGER HIDDEN",
    1,
    "motion_joints(m)",
    fill};

}  // namespace motion::sql
