// motion compare A.bvh B.bvh [--shell D]: position and angle errors of B against A, as JSON.
#include "cli.h"
#include "motion/json_writer.h"
#include "motion/metrics.h"

namespace motion::cli {

int run_compare(const Args& args) {
  StatusOr<Clip> a = load_bvh(args, args.positional[0]);
  if (!a.ok()) return fail(a.status());
  StatusOr<Clip> b = load_bvh(args, args.positional[1]);
  if (!b.ok()) return fail(b.status());
  double shell = 0.0;
  std::string error;
  if (args.has("--shell") && !parse_number_option(args, "--shell", &shell, &error)) {
    return fail(Status(ErrorCode::kInvalidArgument, error));
  }
  StatusOr<ErrorReport> r = compare_clips(*a, *b, shell);
  if (!r.ok()) {
    return fail(
        Status(r.status().code(), args.positional[0] + " and " + args.positional[1] + ": " + r.status().message()));
  }
  const Skeleton& sk = a->skeleton;
  auto name = [&](int node) { return node >= 0 ? sk.nodes[static_cast<std::size_t>(node)].name : std::string(); };
  JsonWriter j;
  j.begin_object();
  j.key("frames").value(r->frames);
  j.key("mean_position_error").value(r->mean_position_error);
  j.key("max_position_error").value(r->max_position_error);
  j.key("max_at").begin_object().key("frame").value(r->max_frame).key("joint").value(name(r->max_node)).end_object();
  j.key("mean_angle_error").value(r->mean_angle_error);
  if (args.has("--shell")) j.key("max_shell_error").value(r->max_shell_error);
  auto write_nodes = [&](const std::vector<NodeError>& list) {
    j.begin_array();
    for (const NodeError& e : list) {
      j.begin_object();
      j.key("joint").value(name(e.node));
      j.key("mean_position_error").value(e.mean_position_error);
      j.key("max_position_error").value(e.max_position_error);
      j.key("max_frame").value(e.max_frame);
      j.end_object();
    }
    j.end_array();
  };
  j.key("per_joint");
  write_nodes(r->per_node);
  j.key("end_effectors");
  write_nodes(r->end_effectors);
  j.end_object();
  Status s = write_stdout(j.str() + "\n");
  return s.ok() ? 0 : fail(s);
}

}  // namespace motion::cli
