// Internal: a cursor over BVH text that knows its line and column.
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <string>
#include <string_view>

#include "motion/status.h"

namespace motion::bvh_internal {

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& source) : text_(text), source_(source) {
    // A UTF-8 byte order mark (Windows editors) is skipped; columns count after it.
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = line_start_ = 3;
  }

  // A remembered position (line and column stay right after the cursor moves on).
  struct Mark {
    std::size_t pos;
    std::size_t line_start;
    int line;
  };
  Mark mark_token() const { return Mark{token_start_, line_start_, line_}; }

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
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '{' || c == '}' || c == '\f' || c == '\v') {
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
    while (last > token_start_ && (text_[last - 1] == ' ' || text_[last - 1] == '\t' || text_[last - 1] == '\r')) {
      --last;
    }
    return text_.substr(token_start_, last - token_start_);
  }
  void rewind_to(std::size_t p) { pos_ = p; }  // within the current line only
  std::size_t token_start() const { return token_start_; }

  // Parses one finite double at the cursor (after skip_blank()); the number must
  // end at a space, tab, CR, LF or the end of the input. Accepts what
  // std::from_chars accepts (decimal, exponent, "-0", ".5", "5.") plus one
  // leading '+'; refuses NaN, infinities and values beyond the double range.
  // Values below the smallest subnormal round to a zero of the same sign.
  Status number(double* out) {
    skip_blank();
    token_start_ = pos_;
    const char* begin = text_.data() + pos_;
    const char* end = text_.data() + text_.size();
    if (begin == end) return error_at(pos_, ErrorCode::kUnexpectedEnd, "expected a number, found the end of the file");
    if (*begin == '\n') return error_at(pos_, ErrorCode::kSyntax, "expected a number, found the end of the line");
    const char* p = begin;
    if (*p == '+') ++p;
    auto [ptr, ec] = std::from_chars(p, end, *out);
    bool bad_end = ptr < end && !(*ptr == ' ' || *ptr == '\t' || *ptr == '\r' || *ptr == '\n');
    if (ec == std::errc::invalid_argument || bad_end || (p != begin && (*p == '-' || *p == '+'))) {
      return error_at(pos_, ErrorCode::kBadNumber, "expected a number, found '" + word_at(pos_) + "'");
    }
    if (ec == std::errc::result_out_of_range) {
      // from_chars leaves *out alone on overflow and on underflow alike; tell
      // them apart from the decimal exponent (no strtod: it follows the locale).
      if (!underflows(p, ptr))
        return error_at(pos_, ErrorCode::kBadNumber, "number out of range: '" + word_at(pos_) + "'");
      *out = *p == '-' ? -0.0 : 0.0;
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
  Status error_at(const Mark& m, ErrorCode code, const std::string& what) const {
    return Status(
        code, source_ + ":" + std::to_string(m.line) + ":" + std::to_string(m.pos - m.line_start + 1) + ": " + what);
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
  // [p, q) is a decimal number that from_chars found out of range: true when
  // its magnitude is below 1 (underflow), false when above (overflow).
  static bool underflows(const char* p, const char* q) {
    if (p < q && *p == '-') ++p;
    long long lead = 0;  // decimal exponent of the first nonzero digit, before the 'e' part
    bool seen_nonzero = false;
    bool after_point = false;
    long long int_digits = 0;
    long long zeros_after_point = 0;
    for (; p < q && *p != 'e' && *p != 'E'; ++p) {
      if (*p == '.') {
        after_point = true;
      } else if (!seen_nonzero) {
        if (*p != '0') {
          seen_nonzero = true;
          if (!after_point) int_digits = 1;
        } else if (after_point) {
          ++zeros_after_point;
        }
      } else if (!after_point && int_digits < (1LL << 40)) {
        ++int_digits;
      }
    }
    lead = int_digits > 0 ? int_digits - 1 : -(zeros_after_point + 1);
    long long exp = 0;
    bool neg = false;
    if (p < q) {  // at 'e'
      ++p;
      if (p < q && (*p == '-' || *p == '+')) neg = *p++ == '-';
      for (; p < q; ++p) {
        if (exp < (1LL << 40)) exp = exp * 10 + (*p - '0');
      }
    }
    return lead + (neg ? -exp : exp) < 0;
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  std::size_t line_start_ = 0;
  std::size_t token_start_ = 0;
  int line_ = 1;
};

}  // namespace motion::bvh_internal
