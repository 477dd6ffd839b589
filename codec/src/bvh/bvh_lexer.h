// Internal: a cursor over BVH text that knows its line and column.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstddef>
#include <string>
#include <string_view>

#include "motion/status.h"

namespace motion::bvh_internal {

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  bool at_end() const { return pos_ >= text_.size(); }
  std::size_t pos() const { return pos_; }
  int line() const { return line_; }
  int column_at(std::size_t p) const { return static_cast<int>(p - line_start_) + 1; }

  // Skips spaces, tabs, CR, LF (and form feeds / vertical tabs).
  void skip_space() {
    while (pos_ < text_.size()) {
      char c = text_[pos_];
      if (c == '\n') {
        ++pos_;
        ++line_;
        line_start_ = pos_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++pos_;
      } else {
        break;
      }
    }
  }
  // Skips spaces and tabs (and CR) but not LF.
  void skip_blank() {
    while (pos_ < text_.size()) {
      char c = text_[pos_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++pos_;
      } else {
        break;
      }
    }
  }
  bool at_line_end() const { return pos_ >= text_.size() || text_[pos_] == '\n'; }
  void consume_newline() {
    if (pos_ < text_.size() && text_[pos_] == '\n') {
      ++pos_;
      ++line_;
      line_start_ = pos_;
    }
  }

  // Next token after skip_space(): '{' and '}' stand alone, otherwise a run of
  // non-space characters. Empty at the end of the input.
  std::string_view next_token() {
    skip_space();
    token_start_ = pos_;
    if (pos_ >= text_.size()) return {};
    char c = text_[pos_];
    if (c == '{' || c == '}') {
      ++pos_;
      return text_.substr(token_start_, 1);
    }
    while (pos_ < text_.size()) {
      c = text_[pos_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '{' || c == '}' || c == '\f' ||
          c == '\v') {
        break;
      }
      ++pos_;
    }
    return text_.substr(token_start_, pos_ - token_start_);
  }
  // Same as next_token() but leaves the cursor where it was.
  std::string_view peek_token() {
    Lexer copy = *this;
    return copy.next_token();
  }
  // Rest of the current line, trimmed, without consuming the newline.
  std::string_view rest_of_line() {
    skip_blank();
    token_start_ = pos_;
    std::size_t end = pos_;
    while (end < text_.size() && text_[end] != '\n') ++end;
    pos_ = end;
    std::size_t last = end;
    while (last > token_start_ && (text_[last - 1] == ' ' || text_[last - 1] == '\t' ||
                                   text_[last - 1] == '\r')) {
      --last;
    }
    return text_.substr(token_start_, last - token_start_);
  }
  void rewind_to(std::size_t p) { pos_ = p; }  // within the current line only
  std::size_t token_start() const { return token_start_; }

  // Parses one finite double at the cursor (after skip_blank()); the number must
  // end at a space, tab, CR, LF or the end of the input.
  Status number(double* out) {
    skip_blank();
    token_start_ = pos_;
    const char* begin = text_.data() + pos_;
    const char* end = text_.data() + text_.size();
    if (begin == end || *begin == '\n') return error_at(pos_, ErrorCode::kUnexpectedEnd, "expected a number");
    const char* p = begin;
    if (*p == '+') ++p;
    auto [ptr, ec] = std::from_chars(p, end, *out);
    bool bad_end = ptr < end && !(*ptr == ' ' || *ptr == '\t' || *ptr == '\r' || *ptr == '\n');
    if (ec == std::errc::invalid_argument || bad_end || (p != begin && (*p == '-' || *p == '+'))) {
      return error_at(pos_, ErrorCode::kBadNumber, "expected a number, found '" + word_at(pos_) + "'");
    }
    if (ec == std::errc::result_out_of_range) {
      // from_chars reports underflow too; accept values that round to zero or a subnormal.
      std::string word = word_at(pos_);
      double v = std::strtod(word.c_str(), nullptr);
      if (std::isinf(v)) return error_at(pos_, ErrorCode::kBadNumber, "number out of range: '" + word + "'");
      *out = v;
    } else if (!std::isfinite(*out)) {
      return error_at(pos_, ErrorCode::kBadNumber, "expected a finite number, found '" + word_at(pos_) + "'");
    }
    pos_ = static_cast<std::size_t>(ptr - text_.data());
    return Status();
  }

  Status error_at(std::size_t p, ErrorCode code, const std::string& what) const {
    // p is on the current line unless it precedes line_start_ (never, by construction).
    return Status(code, source_ + ":" + std::to_string(line_) + ":" + std::to_string(column_at(p)) + ": " + what);
  }
  Status error_here(ErrorCode code, const std::string& what) const { return error_at(pos_, code, what); }
  // The printable word at p (at most 40 characters), for messages.
  std::string word_at(std::size_t p) const {
    std::string w;
    while (p < text_.size() && w.size() < 40) {
      char c = text_[p];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n') break;
      unsigned char u = static_cast<unsigned char>(c);
      if (u < 0x20 || u >= 0x7f) {
        static const char* hex = "0123456789abcdef";
        w += "\\x";
        w += hex[u >> 4];
        w += hex[u & 15];
      } else {
        w += c;
      }
      ++p;
    }
    return w;
  }

 private:
  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  std::size_t line_start_ = 0;
  std::size_t token_start_ = 0;
  int line_ = 1;
};

}  // namespace motion::bvh_internal
