#include "cli_help.h"

#include <map>
#include <string>

namespace motion::cli {
namespace {

struct OptionDoc {
  const char* synopsis;  // "--from A"
  const char* help;      // what it does; ends with its default
};

// Every option outside the encode table (those print from
// motion/encode_option_table.h). bench's --codec and --step are its own.
const std::map<std::string, OptionDoc>& option_docs() {
  static const std::map<std::string, OptionDoc> docs = {
      {"--from", {"--from A", "First frame (0-based). Default: 0."}},
      {"--to", {"--to B", "Last frame (0-based, inclusive). Default: the last frame."}},
      {"--level", {"--level L", "Decode at 1/2^L of the frame rate (frames 0, 2^L, ...). Default: 0 (every frame)."}},
      {"--layer",
       {"--layer Q",
        "Decode a layered stream from its quality layers 0..Q only (docs/format.md 15.3); beyond the last: full "
        "quality. Default: full quality."}},
      {"--layers",
       {"--layers Q",
        "bench library: encode with Q quality layers (the default layer steps) and also measure a "
        "level-3 layer-0 preview. Default: 1."}},
      {"--position-rule",
       {"--position-rule replace|add",
        "How non-root position channels combine with OFFSET (docs/bvh.md). Default: detected from frame 0."}},
      {"--precision",
       {"--precision N",
        "Print every value with N decimals (0..15). Default: exact for lossless streams, else the fewest "
        "decimals that keep rounding within 1/10 of the stream's bound (docs/bvh.md)."}},
      {"--shell",
       {"--shell D", "Also measure points at distance D from each joint (max_shell_error). Default: not measured."}},
      {"--table", {"--table T", "The motion_library table. Default: library."}},
      {"--jobs", {"--jobs N", "Encoding threads. Default: the number of cores."}},
      {"--cluster",
       {"--cluster HOST:PORT,...",
        "A dqlite cluster of motion nodes in place of the database file: the SQL goes to its leader "
        "(docs/cluster.md). Default: the file."}},
      {"--id",
       {"--id N", "node: this node's id (1 founds a new cluster; unique in the cluster). Default: none, required."}},
      {"--address",
       {"--address HOST:PORT", "node: where it listens for clients and the other nodes. Default: none, required."}},
      {"--data",
       {"--data DIR",
        "node: its data directory (Raft log and snapshots; made when missing). Default: none, required."}},
      {"--join",
       {"--join HOST:PORT,...",
        "node: nodes of the running cluster to join as a voter. Default: none (id 1 founds one)."}},
      {"--codec", {"--codec C,...", "Codecs to measure (ikbp, fkbc, spblf, ibkf, dwt). Default: ikbp,spblf."}},
      {"--steps",
       {"--steps S,...", "Step-mode settings to measure. Default: 0.05,0.1,0.2,0.5,1,2 (none with --max-errors)."}},
      {"--max-errors", {"--max-errors E,...", "Max-error settings to measure. Default: none."}},
      {"--step", {"--step S", "archive: the step of the step-mode encode times. Default: 0.2."}},
      {"--force", {"-f, --force", "Overwrite an existing output file. Default: refuse to."}},
      {"--poses", {"--poses N", "thumbnail: the number of poses (1..64), evenly spaced over the clip. Default: 6."}},
      {"--view",
       {"--view front|side|top",
        "thumbnail: the projection: front (x, y), side (z, y) or top (x, z). Default: front."}},
      {"--width", {"--width W", "thumbnail: the image width in pixels (16..4096). Default: 960."}},
      {"--height", {"--height H", "thumbnail: the image height in pixels (16..4096). Default: 160."}},
      {"--joints", {"--joints", "thumbnail: also print where each joint was drawn, as CSV on stdout. Default: off."}},
      {"--host", {"--host H", "serve: the address to listen on. Default: 127.0.0.1 (this machine only)."}},
      {"--port", {"--port P", "serve: the TCP port; 0 takes a free one (printed). Default: 8470."}},
      {"--compare",
       {"--compare DB2",
        "serve: a second library (same table) for the side-by-side mode: each clip against DB2's clip of the "
        "same name, with the per-frame error. Default: none."}},
      {"--x", {"--x R", "search: the x range, LO..HI, LO.., ..HI or one value (file units). Default: any."}},
      {"--y", {"--y R", "search: the y range, as --x. Default: any."}},
      {"--z", {"--z R", "search: the z range, as --x. Default: any."}},
      {"--frame", {"--frame R", "search: the frame range, as --x (0-based, inclusive). Default: any."}},
      {"--clip", {"--clip NAME", "search: this clip only. Default: every clip."}},
      {"--json", {"--json", "Print a JSON array of objects instead of a table. Default: a table."}},
      {"--k", {"-k K, --k K", "nearest: how many frames (1..1000). Default: 10."}},
      {"--exclude",
       {"--exclude clip|N",
        "nearest: leave out the query's clip, or its frames within N of FRAME. Default: nothing left out."}},
  };
  return docs;
}

const OptionDoc kCommonDocs[] = {
    {"-q, --quiet", "Print nothing on stderr but errors (no progress). Default: off."},
    {"-v, --verbose", "Also say on stderr what was read, chosen and written. Default: off."},
    {"-h, --help", "Print this help and exit 0."},
};

void print_doc(const OptionDoc& d, std::ostream& os) { os << "  " << d.synopsis << "\n      " << d.help << "\n"; }

}  // namespace

void print_command_help(const Command& cmd, std::ostream& os) {
  os << "usage: " << cmd.usage << "\n\n" << cmd.summary << "\n\noptions:\n";
  if (cmd.encode_options) os << encode_options_help();
  std::set<std::string> all = cmd.value_options;
  all.insert(cmd.flag_options.begin(), cmd.flag_options.end());
  std::set<std::string> encode_flags;
  if (cmd.encode_options) {
    for (const EncodeOption& o : encode_option_table()) encode_flags.insert(o.flag);
  }
  for (const std::string& name : all) {
    if (encode_flags.count(name)) continue;
    auto it = option_docs().find(name);
    if (it != option_docs().end()) print_doc(it->second, os);
  }
  for (const OptionDoc& d : kCommonDocs) print_doc(d, os);
  os << "\nexit status: 0 done, 1 bad data or a failed read or write, 2 wrong usage, 130 interrupted.\n";
  os << "\nexample:\n  " << cmd.example << "\n";
}

}  // namespace motion::cli
