#pragma once
/// \file text_scanner.h
/// \brief Token reader over an in-memory text file, with line numbers, for the mesh parsers.
///
/// Numbers are read with `std::from_chars` in double precision (a coordinate is never rounded to
/// float); a number that overflows, a non-finite one and a missing one are told apart, and every
/// error names the line it happened on. Private to the io stage.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>

#include "symcorr/core/exceptions.h"

namespace symcorr::io_detail {

class TextScanner {
 public:
  /// `comment` starts a comment that runs to the end of the line ('\0': none).
  /// `first_line`: the line number of the text's first line in the file.
  explicit TextScanner(std::string_view text, char comment = '#', long long first_line = 1)
      : s_(text), line_(first_line), comment_(comment) {}

  /// Line (1-based) of the next unread character.
  long long line() const { return line_; }
  bool at_end() { skip_space(true); return pos_ >= s_.size(); }
  size_t position() const { return pos_; }
  size_t remaining() const { return s_.size() - pos_; }

  /// Skip blanks; with `newlines`, also line breaks and comments.
  void skip_space(bool newlines) {
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (c == '\n') {
        if (!newlines) return;
        ++line_;
        ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++pos_;
      } else if (comment_ != '\0' && c == comment_ && newlines) {
        while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
      } else {
        return;
      }
    }
  }

  /// Next whitespace-separated token (skipping line breaks and comments); empty at the end.
  std::string_view token() {
    skip_space(true);
    return raw_token();
  }

  /// Next token on the current line only; empty when the line has no more.
  std::string_view token_on_line() {
    skip_space(false);
    if (pos_ < s_.size() && comment_ != '\0' && s_[pos_] == comment_) return {};
    return raw_token();
  }

  /// Drop the rest of the current line (including its line break).
  void skip_line() {
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
    if (pos_ < s_.size()) {
      ++pos_;
      ++line_;
    }
  }

  /// The rest of the current line, without its line break (consumed).
  std::string_view rest_of_line() {
    const size_t b = pos_;
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
    std::string_view r = s_.substr(b, pos_ - b);
    if (pos_ < s_.size()) {
      ++pos_;
      ++line_;
    }
    if (!r.empty() && r.back() == '\r') r.remove_suffix(1);
    return r;
  }

  /// The description `what` of a value: a string, or a callable that makes one (called only when
  /// an error is reported, so that the row loops build no strings).
  template <class What>
  static std::string describe(const What& what) {
    if constexpr (std::is_invocable_v<const What&>) return what();
    else return std::string(what);
  }

  /// Parse `tok` as a finite double; `what_` names the value in the error ("x of vertex 3").
  template <class What>
  double to_double(std::string_view tok, const What& what_) const {
    auto what = [&] { return describe(what_); };
    if (tok.empty()) throw error("expected " + what() + ", found the end of the " + end_word());
    std::string_view t = tok;
    if (t.front() == '+') t.remove_prefix(1);
    double v = 0.0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec == std::errc::result_out_of_range) {
      // from_chars reports underflow to zero as out of range too; only overflow is an error.
      if (looks_large(t)) throw error(what() + " '" + std::string(tok) + "' overflows a double (non-finite number)");
      return 0.0;
    }
    if (r.ec != std::errc() || r.ptr != t.data() + t.size())
      throw error("expected a number for " + what() + ", found '" + shorten(tok) + "'");
    if (!std::isfinite(v))
      throw error("non-finite number '" + shorten(tok) + "' for " + what() + " (NaN or infinity in the mesh data)");
    return v;
  }

  /// Parse `tok` as an integer in [lo, hi] (`what_` as in `to_double`).
  template <class What>
  long long to_integer(std::string_view tok, const What& what_, long long lo, long long hi) const {
    auto what = [&] { return describe(what_); };
    if (tok.empty()) throw error("expected " + what() + ", found the end of the " + end_word());
    std::string_view t = tok;
    if (t.front() == '+') t.remove_prefix(1);
    long long v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec == std::errc::result_out_of_range || (r.ec == std::errc() && (v < lo || v > hi)))
      throw error(what() + " '" + shorten(tok) + "' is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "]");
    if (r.ec != std::errc() || r.ptr != t.data() + t.size())
      throw error("expected an integer for " + what() + ", found '" + shorten(tok) + "'");
    return v;
  }

  /// An `InvalidInputError` naming the current line.
  InvalidInputError error(const std::string& message) const {
    return InvalidInputError("line " + std::to_string(line_) + ": " + message);
  }

  /// Set when the caller reads line by line and an empty token means "end of line".
  void set_line_mode(bool on) { line_mode_ = on; }

  static std::string shorten(std::string_view t) {
    std::string s(t.substr(0, 40));
    for (char& c : s)
      if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
    return t.size() > 40 ? s + "..." : s;
  }

 private:
  std::string_view raw_token() {
    const size_t b = pos_;
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v') break;
      if (comment_ != '\0' && c == comment_) break;
      ++pos_;
    }
    return s_.substr(b, pos_ - b);
  }
  const char* end_word() const { return line_mode_ ? "line" : "file"; }
  // Whether a decimal literal's exponent makes it large (overflow) rather than small (underflow).
  static bool looks_large(std::string_view t) {
    const auto e = t.find_first_of("eE");
    if (e == std::string_view::npos) return true;
    return e + 1 < t.size() && t[e + 1] != '-';
  }

  std::string_view s_;
  size_t pos_ = 0;
  long long line_ = 1;
  char comment_;
  bool line_mode_ = false;
};

}  // namespace symcorr::io_detail
