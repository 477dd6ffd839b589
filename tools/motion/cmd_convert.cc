// motion convert IN.bvh OUT.bvh: read and write back, values exact.
#include "cli.h"
#include "cli_io.h"

namespace motion::cli {

int run_convert(const Args& args) {
  StatusOr<Clip> clip = load_bvh(args, args.positional[0]);
  if (!clip.ok()) return fail(clip.status());
  Status s = write_output(args.positional[1], format_bvh(*clip));
  return s.ok() ? 0 : fail(s);
}

}  // namespace motion::cli
