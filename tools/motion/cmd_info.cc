// motion info FILE: one JSON object describing a clip.
#include "cli.h"
#include "cli_io.h"
#include "motion/codec.h"
#include "motion/info_json.h"

namespace motion::cli {

namespace {

int stream_info(const std::string& path, const std::string& data) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(data.data());
  StatusOr<StreamInfo> info = read_stream_info(bytes, data.size());
  if (!info.ok()) return fail(at_path(path, info.status()));
  Status s = write_stdout(stream_info_json(*info) + "\n");
  return s.ok() ? 0 : fail(s);
}

}  // namespace

int run_info(const Args& args) {
  StatusOr<std::string> data = read_input(args.positional[0]);
  if (!data.ok()) return fail(data.status());
  const std::string name = input_name(args.positional[0]);
  if (data->size() >= 4 && data->compare(0, 4, "MOTN") == 0) return stream_info(name, *data);
  StatusOr<Clip> clip = parse_bvh_text(args, name, *data);
  if (!clip.ok()) return fail(clip.status());
  Status s = write_stdout(clip_info_json(*clip) + "\n");
  return s.ok() ? 0 : fail(s);
}

}  // namespace motion::cli
