// The encode option table (motion/encode_option_table.h). How it works: the
// table holds the public descriptors; store() and value_of() map each option
// to its EncodeOptions field by name; field_ok() says whether a field holds a
// value its option accepts or the field's "default" sentinel (codec.h).
#include "motion/encode_option_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "api/codec_table.h"
#include "stream/stream_header.h"

namespace motion {
namespace {

constexpr double kIntMax = std::numeric_limits<int>::max();
constexpr double kMaxSegment = stream::kMaxFrames;
constexpr double kMaxLevels = 8;
constexpr double kHuge = std::numeric_limits<double>::max();

// name, flag, kind, min, max, above_min, flag_sets, coding_mode, metavar, default, help
constexpr EncodeOption kOptions[] = {
    {"codec", "--codec", OptionKind::kCodec, 0, 0, false, false, false, "C", "ikbp", "the codec (docs/codecs.md)"},
    {"lossless", "--lossless", OptionKind::kSwitch, 0, 0, false, true, true, "", "false",
     "lossless mode: the decoded values are the very doubles parsed from the BVH"},
    {"max_error", "--max-error", OptionKind::kNumber, 0, kHuge, true, false, true, "E", "0.001 x the skeleton height",
     "max-error mode (the default mode): the bound on every joint, End Site and virtual point position, in file "
     "length units"},
    {"step", "--step", OptionKind::kNumber, 0, kHuge, true, false, true, "S", "none",
     "step mode: the base quantisation step (degrees for angles, file units for positions)"},
    {"segment", "--segment", OptionKind::kInteger, 1, kMaxSegment, false, false, false, "N",
     "8 s of frames (FKBC, DWT: the power of two above)",
     "frames per segment, the unit of partial decoding; FKBC and DWT: a multiple of 2^levels"},
    {"shell", "--shell", OptionKind::kNumber, 0, kHuge, false, false, false, "D", "0.02 x the skeleton height",
     "max-error mode: the distance of the virtual points"},
    {"lambda", "--lambda", OptionKind::kNumber, 0, kHuge, false, false, false, "L", "by measurement",
     "IKBP: the damping of the inverse kinematics"},
    {"ikbp_revision", "--ikbp-revision", OptionKind::kInteger, 1, 2, false, false, false, "R", "1",
     "IKBP: the model revision; 2: the paper's IK variables and tips (writes a format version-2 stream)"},
    {"ik_velocity", "--ik-velocity", OptionKind::kNumber, 0, 1, false, false, false, "W", "1",
     "IKBP revision 2: the weight of the velocity term in the prediction of the tracks and the IK's start"},
    {"ik_tip_velocity", "--ik-tip-velocity", OptionKind::kNumber, 0, 1, false, false, false, "W", "1",
     "IKBP revision 2: the weight of the velocity term in the prediction of the tips (0: the last frame)"},
    {"levels", "--levels", OptionKind::kInteger, 0, kMaxLevels, false, false, false, "K", "4",
     "FKBC, DWT: wavelet levels; a decode at level L <= K reads only level_bytes[L]"},
    {"roi_joints", "--roi-joints", OptionKind::kNames, 0, 0, false, false, false, "a,b,...", "none",
     "FKBC: joints coded 4 x finer along their chains (End Sites as <joint>_end)"},
    {"roi_frames", "--roi-frames", OptionKind::kFrameRanges, 0, kIntMax, false, false, false, "10-40,100-120", "none",
     "FKBC: frame ranges coded 4 x finer (0-based, inclusive)"},
    {"fk_compensation", "--no-fk-compensation", OptionKind::kSwitch, 0, 0, false, false, false, "", "true",
     "FKBC: whether the FK-compensated angles are coded (false: the true angles, for the ablation)"},
    {"favour_speed", "--favour-speed", OptionKind::kSwitch, 0, 0, false, true, false, "", "false",
     "FKBC, DWT and every lossless stream: code every wavelet or lossless chunk with the table-driven rANS coder, "
     "which decodes faster, instead of the smaller of it and the range coder"},
    {"layers", "--layers", OptionKind::kInteger, 1, stream::kMaxLayers, false, false, false, "Q", "1",
     "FKBC, DWT: quality layers; a decode at layer q < Q reads only layer_bytes[L][q] (writes a format version-2 "
     "stream when Q > 1)"},
    {"layer_steps", "--layer-steps", OptionKind::kIntegers, 1, stream::kMaxLayerStep, false, false, false, "R,...,1",
     "16384,...,256,64,16,1 (the last Q)",
     "FKBC, DWT: each layer's step as a multiple of the final step, one per layer, decreasing, the last 1"},
};

bool is(const EncodeOption& o, const char* name) { return std::string_view(o.name) == name; }

std::string escaped(std::string_view text) {
  std::string out;
  for (char c : text) {
    out += c;
    if (c == '{' || c == '}') out += c;
  }
  return out;
}

std::string placeholder(const EncodeOption& o) { return std::string("{") + o.name + "}"; }

// A caller's text in quotes, in a message: 'Nope'. Control characters are
// shown as \u00XX (a NUL would end the message where SQLite reads it).
std::string quoted(std::string_view text) {
  std::string out = "'";
  for (char c : text) {
    const auto b = static_cast<unsigned char>(c);
    if (b >= 0x20 && b != 0x7F) {
      out += c;
      continue;
    }
    static const char* hex = "0123456789abcdef";
    out += std::string("\\u00") + hex[b >> 4] + hex[b & 15];
  }
  return out + "'";
}

// The frame range a..b as each reader writes it (render: [a, b] in JSON, a-b on the command line).
std::string range_placeholder(int a, int b) { return "{range:" + std::to_string(a) + ":" + std::to_string(b) + "}"; }

std::string number_text(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

// "spblf, ikbp, ..." (JSON: quoted), from the codec table.
std::string codec_list(bool json) {
  std::string s;
  for (const codecs::CodecEntry& c : codecs::codec_table()) {
    s += (s.empty() ? "" : ", ") + (json ? "\"" + std::string(c.name) + "\"" : std::string(c.name));
  }
  return s;
}

// "fkbc and dwt": the codecs whose entry has `property`.
std::string codecs_with(bool codecs::CodecEntry::*property) {
  std::vector<std::string> names;
  for (const codecs::CodecEntry& c : codecs::codec_table()) {
    if (c.*property) names.emplace_back(c.name);
  }
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  return s;
}

// "{levels} must be an integer 0..8" [+ ", not <shown>"]
OptionError must_be(const EncodeOption& o, const std::string& shown = "") {
  std::string m = placeholder(o) + " must be {values:" + o.name + "}";
  if (!shown.empty()) m += ", not " + escaped(shown);
  return OptionError{m};
}

bool in_range(const EncodeOption& o, double x, bool whole) {
  if (!std::isfinite(x) || x > o.max || (o.above_min ? !(x > o.min) : !(x >= o.min))) return false;
  return !whole || x == std::floor(x);
}
bool in_range(const EncodeOption& o, double x) { return in_range(o, x, o.kind == OptionKind::kInteger); }

// kFrameRanges: whole frame numbers in the option's range, from <= to.
bool ranges_ok(const EncodeOption& o, const std::vector<std::pair<double, double>>& ranges) {
  return std::all_of(ranges.begin(), ranges.end(), [&](const std::pair<double, double>& r) {
    return in_range(o, r.first, true) && in_range(o, r.second, true) && r.first <= r.second;
  });
}

// Whether a field holds what its option accepts, or its "default" sentinel.
bool field_ok(const EncodeOption& o, const EncodeOptions& v) {
  if (is(o, "max_error")) return v.mode != CodingMode::kMaxError || (std::isfinite(v.max_error) && v.max_error >= 0);
  if (is(o, "step")) return v.mode != CodingMode::kStep || in_range(o, v.step);
  if (is(o, "segment")) return v.segment == 0 || in_range(o, v.segment);
  if (is(o, "shell")) return std::isfinite(v.shell);    // < 0: the default
  if (is(o, "lambda")) return std::isfinite(v.lambda);  // < 0: the default
  if (is(o, "levels")) return v.levels < 0 || in_range(o, v.levels);
  if (is(o, "ikbp_revision")) return v.ikbp_revision == 0 || in_range(o, v.ikbp_revision);
  if (is(o, "ik_velocity")) return v.ik_velocity < 0 || in_range(o, v.ik_velocity);
  if (is(o, "ik_tip_velocity")) return v.ik_tip_velocity < 0 || in_range(o, v.ik_tip_velocity);
  if (is(o, "layers")) return v.layers == 0 || in_range(o, v.layers);
  if (is(o, "layer_steps")) {
    return std::all_of(v.layer_steps.begin(), v.layer_steps.end(), [&](int r) { return in_range(o, r); });
  }
  if (is(o, "roi_frames")) {
    for (const auto& [a, b] : v.roi_frames) {
      if (a < 0 || b < a) return false;
    }
  }
  return true;
}

void store(const EncodeOption& o, const OptionValue& value, EncodeOptions* out) {
  if (is(o, "codec")) parse_codec_name(std::get<std::string>(value), &out->codec);
  if (is(o, "lossless")) {
    if (std::get<bool>(value)) {
      out->mode = CodingMode::kLossless;
    } else if (out->mode == CodingMode::kLossless) {
      out->mode = CodingMode::kMaxError;
    }
  }
  if (is(o, "max_error")) {
    out->max_error = std::get<double>(value);
    out->mode = CodingMode::kMaxError;
  }
  if (is(o, "step")) {
    out->step = std::get<double>(value);
    out->mode = CodingMode::kStep;
  }
  if (is(o, "segment")) out->segment = static_cast<int>(std::get<double>(value));
  if (is(o, "shell")) out->shell = std::get<double>(value);
  if (is(o, "lambda")) out->lambda = std::get<double>(value);
  if (is(o, "levels")) out->levels = static_cast<int>(std::get<double>(value));
  if (is(o, "ikbp_revision")) out->ikbp_revision = static_cast<int>(std::get<double>(value));
  if (is(o, "ik_velocity")) out->ik_velocity = std::get<double>(value);
  if (is(o, "ik_tip_velocity")) out->ik_tip_velocity = std::get<double>(value);
  if (is(o, "roi_joints")) out->roi_joints = std::get<std::vector<std::string>>(value);
  if (is(o, "roi_frames")) {
    out->roi_frames.clear();
    for (const auto& [a, b] : std::get<std::vector<std::pair<double, double>>>(value)) {
      out->roi_frames.emplace_back(static_cast<int>(a), static_cast<int>(b));
    }
  }
  if (is(o, "fk_compensation")) out->fk_compensation = std::get<bool>(value);
  if (is(o, "favour_speed")) out->favour_speed = std::get<bool>(value);
  if (is(o, "layers")) out->layers = static_cast<int>(std::get<double>(value));
  if (is(o, "layer_steps")) {
    out->layer_steps.clear();
    for (double r : std::get<std::vector<double>>(value)) out->layer_steps.push_back(static_cast<int>(r));
  }
}

// The variant alternative each kind takes.
std::size_t alternative(OptionKind kind) {
  switch (kind) {
    case OptionKind::kSwitch: return 1;
    case OptionKind::kNumber:
    case OptionKind::kInteger: return 2;
    case OptionKind::kCodec: return 3;
    case OptionKind::kNames: return 4;
    case OptionKind::kFrameRanges: return 5;
    case OptionKind::kIntegers: return 6;
  }
  return 0;
}

std::optional<double> parse_number(std::string_view text) {
  double x = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), x);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size()) return std::nullopt;
  return x;
}

std::vector<std::string> split_commas(std::string_view text) {
  std::vector<std::string> out;
  std::stringstream in{std::string(text)};
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace

std::span<const EncodeOption> encode_option_table() { return kOptions; }

const EncodeOption* find_encode_option(std::string_view name) {
  for (const EncodeOption& o : kOptions) {
    if (name == o.name) return &o;
  }
  return nullptr;
}

std::string option_display_name(const EncodeOption& option, OptionSyntax syntax) {
  return syntax == OptionSyntax::kJson ? std::string("\"") + option.name + "\"" : std::string(option.flag);
}

std::string option_values_text(const EncodeOption& o, OptionSyntax syntax) {
  const bool json = syntax == OptionSyntax::kJson;
  switch (o.kind) {
    case OptionKind::kCodec: {
      std::string s = "one of " + codec_list(json);
      return s;
    }
    case OptionKind::kSwitch: return json ? "true or false" : "given without a value";
    case OptionKind::kNumber:
      if (o.max < kHuge) return "a number " + number_text(o.min) + ".." + number_text(o.max);
      return std::string("a number ") + (o.above_min ? "> " : ">= ") + number_text(o.min);
    case OptionKind::kInteger:
      if (o.max >= kIntMax) return "an integer >= " + number_text(o.min);
      return "an integer " + number_text(o.min) + ".." + number_text(o.max);
    case OptionKind::kNames: return json ? "an array of joint names" : "joint names a,b,...";
    case OptionKind::kFrameRanges:
      return json ? "an array of [from, to] frame pairs (0-based, inclusive, from <= to)"
                  : "frame ranges A-B,C-D (0-based, inclusive, A <= B; C alone is C-C)";
    case OptionKind::kIntegers:
      return std::string(json ? "an array of integers " : "integers a,b,... each ") + number_text(o.min) + ".." +
             number_text(o.max);
  }
  return "";
}

std::string OptionError::render(OptionSyntax syntax) const {
  std::string out;
  for (std::size_t i = 0; i < message.size(); ++i) {
    const char c = message[i];
    if ((c == '{' || c == '}') && i + 1 < message.size() && message[i + 1] == c) {
      out += c;
      ++i;
      continue;
    }
    const std::size_t close = c == '{' ? message.find('}', i) : std::string::npos;
    if (close == std::string::npos) {
      out += c;
      continue;
    }
    std::string_view name(message.data() + i + 1, close - i - 1);
    if (name.rfind("range:", 0) == 0) {
      const std::string_view a = name.substr(6, name.find(':', 6) - 6);
      const std::string_view b = name.substr(name.find(':', 6) + 1);
      out += syntax == OptionSyntax::kJson ? "[" + std::string(a) + ", " + std::string(b) + "]"
                                           : std::string(a) + "-" + std::string(b);
      i = close;
      continue;
    }
    const bool values = name.rfind("values:", 0) == 0;
    if (values) name.remove_prefix(7);
    const EncodeOption* o = find_encode_option(name);
    if (!o) {
      out += c;
      continue;
    }
    out += values ? option_values_text(*o, syntax) : option_display_name(*o, syntax);
    i = close;
  }
  return out;
}

std::optional<OptionError> EncodeOptionSetter::set(const EncodeOption& o, const OptionValue& value) {
  if (value.index() != alternative(o.kind)) return must_be(o);
  switch (o.kind) {
    case OptionKind::kCodec: {
      CodecId c;
      const std::string& name = std::get<std::string>(value);
      if (!parse_codec_name(name, &c)) return must_be(o, quoted(name));
      break;
    }
    case OptionKind::kNumber:
    case OptionKind::kInteger:
      if (!in_range(o, std::get<double>(value))) return must_be(o, number_text(std::get<double>(value)));
      break;
    case OptionKind::kFrameRanges:
      if (!ranges_ok(o, std::get<std::vector<std::pair<double, double>>>(value))) return must_be(o);
      break;
    case OptionKind::kIntegers:
      for (double x : std::get<std::vector<double>>(value)) {
        if (!in_range(o, x)) return must_be(o, number_text(x));
      }
      break;
    case OptionKind::kSwitch:
    case OptionKind::kNames: break;
  }
  store(o, value, &options_);
  const bool mode_given = o.coding_mode && (o.kind != OptionKind::kSwitch || std::get<bool>(value));
  if (mode_given && std::find(modes_.begin(), modes_.end(), &o) == modes_.end()) modes_.push_back(&o);
  return std::nullopt;
}

std::optional<OptionError> EncodeOptionSetter::set_text(const EncodeOption& o, std::string_view text) {
  const std::string shown = quoted(text);
  switch (o.kind) {
    case OptionKind::kCodec: return set(o, std::string(text));
    case OptionKind::kSwitch: {
      if (text != "true" && text != "false") return must_be(o, shown);
      return set(o, text == "true");
    }
    case OptionKind::kNumber:
    case OptionKind::kInteger: {
      const std::optional<double> x = parse_number(text);
      if (!x) return must_be(o, shown);
      return set(o, *x);
    }
    case OptionKind::kNames: return set(o, split_commas(text));
    case OptionKind::kIntegers: {
      std::vector<double> values;
      for (const std::string& item : split_commas(text)) {
        const std::optional<double> x = parse_number(item);
        if (!x) return must_be(o, quoted(item));
        values.push_back(*x);
      }
      return set(o, values);
    }
    case OptionKind::kFrameRanges: {
      std::vector<std::pair<double, double>> ranges;
      for (const std::string& item : split_commas(text)) {
        const std::size_t dash = item.find('-', 1);
        const std::optional<double> a = parse_number(std::string_view(item).substr(0, dash));
        const std::optional<double> b =
            dash == std::string::npos ? a : parse_number(std::string_view(item).substr(dash + 1));
        if (!a || !b) return must_be(o, quoted(item));
        ranges.emplace_back(*a, *b);
      }
      if (!ranges_ok(o, ranges)) return must_be(o, shown);
      return set(o, ranges);
    }
  }
  return must_be(o);
}

namespace {

// Layer steps: one per layer, strictly decreasing, the last 1; without them
// the default has at most as many layers as kDefaultLayerSteps. Steps alone
// give the layer count.
std::optional<OptionError> check_layer_steps(const EncodeOptions& options) {
  const int layers = layer_count(options);
  const std::vector<int>& r = options.layer_steps;
  if (r.empty()) {
    const int defaults = static_cast<int>(std::size(kDefaultLayerSteps));
    if (layers > defaults) {
      return OptionError{"{layers} above " + std::to_string(defaults) + " needs {layer_steps}"};
    }
    return std::nullopt;
  }
  if (static_cast<int>(r.size()) != layers) {
    return OptionError{"{layer_steps} must give one step per layer: " + std::to_string(layers) + " ({layers}), not " +
                       std::to_string(r.size())};
  }
  for (std::size_t j = 1; j < r.size(); ++j) {
    if (r[j] >= r[j - 1]) return OptionError{"{layer_steps} must decrease from layer to layer"};
  }
  if (r.back() != 1) return OptionError{"{layer_steps} must end with 1 (the final step)"};
  return std::nullopt;
}

}  // namespace

std::optional<OptionError> EncodeOptionSetter::finish() const {
  if (modes_.size() > 1) {
    std::string m = "give at most one of ";
    for (const EncodeOption& o : kOptions) {
      if (o.coding_mode) m += (m.back() == ' ' ? "" : ", ") + placeholder(o);
    }
    return OptionError{m};
  }
  return check_encode_options(options_);
}

std::optional<OptionError> check_encode_options(const EncodeOptions& options, const Clip* clip) {
  for (const EncodeOption& o : kOptions) {
    if (!field_ok(o, options)) return must_be(o);
  }
  const codecs::CodecEntry* codec = codecs::find_codec(options.codec);
  if (!codec)
    return OptionError{"{codec} must be one of " + codec_list(false) + ", not id " +
                       std::to_string(static_cast<int>(options.codec))};
  const bool wavelet = codec->wavelet;
  if (options.levels >= 0 && !wavelet) {
    return OptionError{"{levels} applies to the " + codecs_with(&codecs::CodecEntry::wavelet) + " codecs"};
  }
  if ((options.layers > 1 || !options.layer_steps.empty()) && (!wavelet || options.mode == CodingMode::kLossless)) {
    return OptionError{"{layers} and {layer_steps} apply to the lossy " + codecs_with(&codecs::CodecEntry::wavelet) +
                       " codecs"};
  }
  if (std::optional<OptionError> e = check_layer_steps(options)) return e;
  if ((!options.roi_joints.empty() || !options.roi_frames.empty()) && !codec->roi) {
    return OptionError{"{roi_joints} and {roi_frames} apply to the " + codecs_with(&codecs::CodecEntry::roi) +
                       " codec"};
  }
  if (wavelet && options.mode != CodingMode::kLossless && options.segment > 0) {
    const int least = 1 << (options.levels >= 0 ? options.levels : kDefaultWaveletLevels);
    if (options.segment % least != 0) {
      return OptionError{"{segment} must be a multiple of 2^levels = " + std::to_string(least) + " with the " +
                         codecs_with(&codecs::CodecEntry::wavelet) + " codecs, not " + std::to_string(options.segment)};
    }
  }
  if (!clip) return std::nullopt;
  for (const std::string& name : options.roi_joints) {
    if (clip->skeleton.find(name) < 0) return OptionError{"{roi_joints}: no joint named " + escaped(quoted(name))};
  }
  for (const auto& [a, b] : options.roi_frames) {
    if (b >= clip->frames) {
      return OptionError{"{roi_frames}: " + range_placeholder(a, b) + " is not within the clip's frames 0.." +
                         std::to_string(clip->frames - 1)};
    }
  }
  return std::nullopt;
}

std::optional<OptionValue> encode_option_value(const EncodeOption& o, const EncodeOptions& v) {
  if (is(o, "codec")) return std::string(codec_name(v.codec));
  if (is(o, "lossless") && v.mode == CodingMode::kLossless) return true;
  if (is(o, "max_error") && v.mode == CodingMode::kMaxError && v.max_error > 0) return v.max_error;
  if (is(o, "step") && v.mode == CodingMode::kStep) return v.step;
  if (is(o, "segment") && v.segment > 0) return static_cast<double>(v.segment);
  if (is(o, "shell") && v.shell >= 0) return v.shell;
  if (is(o, "lambda") && v.lambda >= 0) return v.lambda;
  if (is(o, "levels") && v.levels >= 0) return static_cast<double>(v.levels);
  if (is(o, "ikbp_revision") && v.ikbp_revision > 0) return static_cast<double>(v.ikbp_revision);
  if (is(o, "ik_velocity") && v.ik_velocity >= 0) return v.ik_velocity;
  if (is(o, "ik_tip_velocity") && v.ik_tip_velocity >= 0) return v.ik_tip_velocity;
  if (is(o, "roi_joints") && !v.roi_joints.empty()) return v.roi_joints;
  if (is(o, "roi_frames") && !v.roi_frames.empty()) {
    std::vector<std::pair<double, double>> r;
    for (const auto& [a, b] : v.roi_frames) r.emplace_back(a, b);
    return r;
  }
  if (is(o, "fk_compensation") && !v.fk_compensation) return false;
  if (is(o, "favour_speed") && v.favour_speed) return true;
  if (is(o, "layers") && v.layers > 0) return static_cast<double>(v.layers);
  if (is(o, "layer_steps") && !v.layer_steps.empty())
    return std::vector<double>(v.layer_steps.begin(), v.layer_steps.end());
  return std::nullopt;
}

}  // namespace motion
