#include "cli.h"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli_io.h"
#include "filmstrip.h"

namespace motion::cli {

bool parse_args(const Command& cmd, int argc, char** argv, int first, Args* out) {
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    for (const auto& [short_flag, long_flag] : kShortFlags) {
      if (a == short_flag) a = long_flag;
    }
    if (a.size() > 1 && a[0] == '-' && a[1] != '-') {
      usage_error(cmd, "unknown option " + a);
      return false;
    }
    if (a.size() > 2 && a.rfind("--", 0) == 0) {
      std::string name = a;
      std::string value;
      bool inline_value = false;
      if (auto eq = a.find('='); eq != std::string::npos) {
        name = a.substr(0, eq);
        value = a.substr(eq + 1);
        inline_value = true;
      }
      if (cmd.value_options.count(name)) {
        if (!inline_value) {
          if (i + 1 >= argc) {
            usage_error(cmd, "option " + name + " needs a value");
            return false;
          }
          value = argv[++i];
        }
        out->options[name] = value;
      } else if ((cmd.flag_options.count(name) || name == "--quiet" || name == "--verbose") && !inline_value) {
        out->options[name] = "";
      } else {
        usage_error(cmd, "unknown option " + name);
        return false;
      }
    } else {
      out->positional.push_back(a);
    }
  }
  // A library command's --cluster stands in for its first argument, the database file.
  const std::size_t cluster = cmd.value_options.count("--cluster") && out->has("--cluster") ? 1 : 0;
  if (out->positional.size() + cluster < cmd.min_positional || out->positional.size() + cluster > cmd.max_positional) {
    usage_error(cmd, "wrong number of arguments");
    return false;
  }
  return true;
}

int fail(const Status& status) {
  std::cerr << "motion: " << status.message() << "\n";
  return kExitFailure;
}

int usage_error(const Command& cmd, const std::string& what) {
  std::cerr << "motion: " << what << "\nusage: " << cmd.usage << "\n";
  return kExitUsage;
}

int usage_fail(const std::string& command, const std::string& what) {
  std::cerr << "motion: " << what << "\n(motion " << command << " --help lists the options)\n";
  return kExitUsage;
}

namespace {
Verbosity g_verbosity = Verbosity::kNormal;
}  // namespace

void set_verbosity(Verbosity v) { g_verbosity = v; }
Verbosity verbosity() { return g_verbosity; }
void note(const std::string& line) {
  if (g_verbosity == Verbosity::kVerbose) std::cerr << "motion: " << line << "\n";
}

namespace {

StatusOr<BvhReadOptions> read_options(const Args& args) {
  BvhReadOptions opt;
  if (args.has("--position-rule")) {
    std::string r = args.get("--position-rule");
    if (r == "replace") {
      opt.position_rule = PositionRule::kReplace;
    } else if (r == "add") {
      opt.position_rule = PositionRule::kAdd;
    } else {
      return Status(ErrorCode::kInvalidArgument, "--position-rule must be 'replace' or 'add', not '" + r + "'");
    }
  }
  return opt;
}

}  // namespace

StatusOr<Clip> load_bvh(const Args& args, const std::string& path) {
  MOTION_ASSIGN_OR_RETURN(BvhReadOptions opt, read_options(args));
  if (!is_stdio(path)) return read_bvh_file(path, opt);
  MOTION_ASSIGN_OR_RETURN(std::string text, read_input(path));
  return parse_bvh(text, input_name(path), opt);
}

StatusOr<Clip> parse_bvh_text(const Args& args, const std::string& path, const std::string& text) {
  MOTION_ASSIGN_OR_RETURN(BvhReadOptions opt, read_options(args));
  return parse_bvh(text, path, opt);
}

bool parse_count_option(const Args& args, const std::string& name, const std::string& what, int fallback, int* out,
                        std::string* error) {
  if (!args.has(name)) {
    *out = fallback;
    return true;
  }
  std::string v = args.get(name);
  int x = 0;
  auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec != std::errc() || ptr != v.data() + v.size() || x < 0) {
    *error = name + " takes " + what + " (0 or more), not '" + v + "'";
    return false;
  }
  *out = x;
  return true;
}

bool parse_frame_option(const Args& args, const std::string& name, int fallback, int* out, std::string* error) {
  return parse_count_option(args, name, "a frame number", fallback, out, error);
}

namespace {

bool parse_number(const std::string& name, const std::string& v, double* out, std::string* error) {
  double x = 0;
  auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (v.empty() || ec != std::errc() || ptr != v.data() + v.size() || !std::isfinite(x) || x < 0) {
    *error = name + " takes a number (0 or more), not '" + v + "'";
    return false;
  }
  *out = x;
  return true;
}

}  // namespace

bool parse_number_option(const Args& args, const std::string& name, double* out, std::string* error) {
  return parse_number(name, args.get(name), out, error);
}

bool parse_number_list(const Args& args, const std::string& name, const std::string& fallback, std::vector<double>* out,
                       std::string* error) {
  out->clear();
  for (const std::string& item : split_list(args.has(name) ? args.get(name) : fallback)) {
    double x = 0;
    if (!parse_number(name, item, &x, error)) return false;
    out->push_back(x);
  }
  return true;
}

Status flag_error(const OptionError& error) {
  return Status(ErrorCode::kInvalidArgument, error.render(OptionSyntax::kCommandLine));
}

Status parse_encode_options(const Args& args, EncodeOptions* o) {
  EncodeOptionSetter setter(*o);
  for (const EncodeOption& option : encode_option_table()) {
    if (!args.has(option.flag)) continue;
    const std::optional<OptionError> e = option.kind == OptionKind::kSwitch
                                             ? setter.set(option, option.flag_sets)
                                             : setter.set_text(option, args.get(option.flag));
    if (e) return flag_error(*e);
  }
  if (std::optional<OptionError> e = setter.finish()) return flag_error(*e);
  *o = setter.options();
  return Status();
}

namespace {

std::set<std::string> with_encode_flags(std::set<std::string> more, bool switches) {
  for (const EncodeOption& o : encode_option_table()) {
    if ((o.kind == OptionKind::kSwitch) == switches) more.insert(o.flag);
  }
  return more;
}

// "--max-error E", "--lossless", "--codec ikbp|fkbc|..."
std::string flag_with_value(const EncodeOption& o) {
  if (o.kind == OptionKind::kSwitch) return o.flag;
  if (o.kind != OptionKind::kCodec) return std::string(o.flag) + " " + o.metavar;
  std::string names = option_values_text(o, OptionSyntax::kCommandLine);  // "one of a, b, c"
  names = names.substr(names.find(" of ") + 4);
  for (std::size_t at; (at = names.find(", ")) != std::string::npos;) names.replace(at, 2, "|");
  return std::string(o.flag) + " " + names;
}

}  // namespace

std::set<std::string> with_encode_value_flags(std::set<std::string> more) { return with_encode_flags(more, false); }
std::set<std::string> with_encode_switch_flags(std::set<std::string> more) { return with_encode_flags(more, true); }

std::string encode_options_usage() {
  std::string out;
  bool in_modes = false;
  for (const EncodeOption& o : encode_option_table()) {
    if (o.coding_mode && in_modes) {
      out += " | " + flag_with_value(o);
      continue;
    }
    if (in_modes) out += "]";
    out += (out.empty() ? "[" : " [") + flag_with_value(o);
    in_modes = o.coding_mode;
    if (!in_modes) out += "]";
  }
  return in_modes ? out + "]" : out;
}

std::string encode_options_help() {
  std::string out;
  for (const EncodeOption& o : encode_option_table()) {
    out += "  " + flag_with_value(o) + "\n      " + o.help;
    if (o.kind != OptionKind::kSwitch && o.kind != OptionKind::kCodec) {
      out += "; " + option_values_text(o, OptionSyntax::kCommandLine);
    }
    out += ". Default: " + std::string(o.default_value) + ".\n";
  }
  return out;
}

bool parse_precision_option(const Args& args, int* out, std::string* error) {
  *out = kExactDecimals;
  if (!args.has("--precision")) return true;
  if (!parse_frame_option(args, "--precision", 0, out, error) || *out > kMaxPrintDecimals) {
    *error = "--precision takes decimals 0.." + std::to_string(kMaxPrintDecimals) + ", not '" +
             args.get("--precision") + "'";
    return false;
  }
  return true;
}

BvhPrecision output_precision(const Args& args, const StreamInfo& info, const Clip& clip) {
  int decimals = kExactDecimals;
  std::string error;
  if (parse_precision_option(args, &decimals, &error) && decimals != kExactDecimals) return fixed_precision(decimals);
  return stream_precision(info, clip);
}

std::string precision_text(const BvhPrecision& p) {
  if (p.exact()) return "exact values";
  auto text = [](int d) { return d < 0 ? std::string("exact") : std::to_string(d); };
  return text(p.position_decimals) + " decimals for positions, " + text(p.rotation_decimals) + " for rotations";
}

namespace {

// The check of one option's value; false with a message.
using OptionCheck = bool (*)(const Args& args, const std::string& name, std::string* error);

bool check_frame(const Args& args, const std::string& name, std::string* error) {
  int x = 0;
  return parse_frame_option(args, name, 0, &x, error);
}
bool check_jobs(const Args& args, const std::string& name, std::string* error) {
  int x = 0;
  if (parse_frame_option(args, name, 1, &x, error) && x >= 1) return true;
  *error = name + " takes a number of threads (1 or more), not '" + args.get(name) + "'";
  return false;
}
bool check_layers(const Args& args, const std::string& name, std::string* error) {
  int x = 0;
  if (parse_count_option(args, name, "a layer count", 1, &x, error) && x >= 1 && x <= 16) return true;
  *error = name + " takes a layer count (1..16), not '" + args.get(name) + "'";
  return false;
}
bool check_number(const Args& args, const std::string& name, std::string* error) {
  double x = 0;
  return parse_number_option(args, name, &x, error);
}
bool check_numbers(const Args& args, const std::string& name, std::string* error) {
  std::vector<double> x;
  return parse_number_list(args, name, "", &x, error);
}
bool check_precision(const Args& args, const std::string&, std::string* error) {
  int x = 0;
  return parse_precision_option(args, &x, error);
}
bool check_position_rule(const Args& args, const std::string&, std::string* error) {
  StatusOr<BvhReadOptions> o = read_options(args);
  if (!o.ok()) *error = o.status().message();
  return o.ok();
}
bool check_codec_list(const Args& args, const std::string& name, std::string* error) {
  for (const std::string& item : split_list(args.get(name))) {
    CodecId c;
    if (!parse_codec_name(item, &c)) {
      *error = name + ": unknown codec '" + item + "'";
      return false;
    }
  }
  return true;
}
bool check_name(const Args& args, const std::string& name, std::string* error) {
  if (!args.get(name).empty()) return true;
  *error = name + " takes a name, not ''";
  return false;
}

// A whole number within [lo, hi], or an error that names the option and says `what`.
bool check_int_in(const Args& args, const std::string& name, int lo, int hi, const std::string& what,
                  std::string* error) {
  int x = 0;
  if (parse_frame_option(args, name, lo, &x, error) && x >= lo && x <= hi) return true;
  *error = name + ": " + what + " must be " + std::to_string(lo) + ".." + std::to_string(hi) + ", not '" +
           args.get(name) + "'";
  return false;
}
bool check_poses(const Args& args, const std::string& name, std::string* error) {
  return check_int_in(args, name, 1, kMaxFilmstripPoses, "poses", error);
}
bool check_pixels(const Args& args, const std::string& name, std::string* error) {
  return check_int_in(args, name, kMinFilmstripPixels, kMaxFilmstripPixels, "width and height (pixels)", error);
}
bool check_port(const Args& args, const std::string& name, std::string* error) {
  return check_int_in(args, name, 0, 65535, "the port", error);
}

bool check_view(const Args& args, const std::string& name, std::string* error) {
  FilmstripView view;
  if (parse_filmstrip_view(args.get(name), &view)) return true;
  *error = name + " must be front, side or top, not '" + args.get(name) + "'";
  return false;
}

bool check_range(const Args& args, const std::string& name, std::string* error) {
  Range r;
  return parse_range_option(args, name, &r, error);
}

const std::map<std::string, OptionCheck>& option_checks() {
  static const std::map<std::string, OptionCheck> checks = {
      {"--from", check_frame},
      {"--to", check_frame},
      {"--level", check_frame},
      {"--jobs", check_jobs},
      {"--layer", check_frame},
      {"--layers", check_layers},
      {"--shell", check_number},
      {"--step", check_number},
      {"--steps", check_numbers},
      {"--max-errors", check_numbers},
      {"--precision", check_precision},
      {"--position-rule", check_position_rule},
      {"--codec", check_codec_list},
      {"--table", check_name},
      {"--poses", check_poses},
      {"--width", check_pixels},
      {"--height", check_pixels},
      {"--view", check_view},
      {"--port", check_port},
      {"--host", check_name},
      {"--x", check_range},
      {"--y", check_range},
      {"--z", check_range},
      {"--frame", check_range},
      {"--k", check_frame},
      {"--clip", check_name},
  };
  return checks;
}

}  // namespace

Status check_option_values(const Command& cmd, const Args& args) {
  if (cmd.encode_options) {
    EncodeOptions o;
    MOTION_RETURN_IF_ERROR(parse_encode_options(args, &o));
  }
  std::set<std::string> encode_flags;
  if (cmd.encode_options) {
    for (const EncodeOption& o : encode_option_table()) encode_flags.insert(o.flag);
  }
  for (const auto& [name, value] : args.options) {
    if (encode_flags.count(name)) continue;
    auto it = option_checks().find(name);
    std::string error;
    if (it != option_checks().end() && !it->second(args, name, &error)) {
      return Status(ErrorCode::kInvalidArgument, error);
    }
  }
  return Status();
}

bool parse_range_option(const Args& args, const std::string& name, Range* out, std::string* error) {
  const std::string v = args.get(name);
  const std::size_t dots = v.find("..");
  auto number = [](const std::string& text, std::optional<double>* to) {
    double x = 0;
    auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
    if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(x)) return false;
    *to = x;
    return true;
  };
  bool ok = false;
  if (dots == std::string::npos) {
    ok = number(v, &out->lo);
    out->hi = out->lo;
  } else {
    const std::string lo = v.substr(0, dots);
    const std::string hi = v.substr(dots + 2);
    ok = (!lo.empty() || !hi.empty()) && (lo.empty() || number(lo, &out->lo)) && (hi.empty() || number(hi, &out->hi));
  }
  if (!ok) *error = name + " takes a range LO..HI (either end may be left out) or one value, not '" + v + "'";
  return ok;
}

Status parse_range(const Args& args, int frames, int* from, int* to) {
  std::string error;
  if (!parse_frame_option(args, "--from", 0, from, &error) ||
      !parse_frame_option(args, "--to", frames - 1, to, &error)) {
    return Status(ErrorCode::kInvalidArgument, error);
  }
  return Status();
}

Status at_path(const std::string& path, const Status& status) {
  return Status(status.code(), path + ": " + status.message());
}

StatusOr<LoadedStream> load_stream(const std::string& path) {
  LoadedStream s;
  MOTION_ASSIGN_OR_RETURN(s.bytes, read_input(path));
  StatusOr<StreamInfo> info = read_stream_info(s.data(), s.size());
  if (!info.ok()) return at_path(input_name(path), info.status());
  s.info = std::move(info).value();
  return s;
}

Status write_stdout(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::fflush(stdout) != 0) {
    return Status(ErrorCode::kIo, "<stdout>: write error");
  }
  return Status();
}

std::pair<std::size_t, double> run_command(const std::string& cmd) {
  const auto t0 = std::chrono::steady_clock::now();
  std::FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {0, -1.0};
  char buf[1 << 16];
  std::size_t total = 0;
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) total += n;
  const int rc = pclose(p);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {total, rc == 0 ? s : -1.0};
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace motion::cli
