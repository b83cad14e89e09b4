#include "fourpop/api/strict_json.hpp"

#include <google/protobuf/descriptor.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "fourpop/error.hpp"

namespace fourpop::api {
namespace {

namespace pb = google::protobuf;

constexpr std::size_t kShownBytes = 48;

std::string shorten(std::string_view text) {
  std::size_t cut = std::min(text.size(), kShownBytes);
  while (cut > 0 && cut < text.size() && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80)
    --cut;
  // Control bytes and random (not UTF-8) bytes are shown escaped, never raw.
  std::string out = printable(text.substr(0, cut));
  if (cut < text.size()) out += "…";
  return out;
}

// protobuf's JSON name of a field is lowerCamelCase; both spellings set the same field.
std::string snake_case(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c >= 'A' && c <= 'Z') {
      out += '_';
      out += static_cast<char>(c - 'A' + 'a');
    } else {
      out += c;
    }
  }
  return out;
}

// What the schema (when there is one) says the value at hand is: the value of `field`, or for the
// document itself a `message`. Both null: unknown (protobuf refuses unknown fields later).
struct Expect {
  const pb::Descriptor* message = nullptr;
  const pb::FieldDescriptor* field = nullptr;
};

// Field types whose JSON value must be a bare number. protobuf writes 64-bit integers as quoted
// decimals (so it reads them back), and accepts any of these quoted, hex and '+' included.
bool is_number(const pb::FieldDescriptor& field) {
  switch (field.cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_DOUBLE:
    case pb::FieldDescriptor::CPPTYPE_FLOAT:
    case pb::FieldDescriptor::CPPTYPE_INT32:
    case pb::FieldDescriptor::CPPTYPE_UINT32:
    case pb::FieldDescriptor::CPPTYPE_INT64:
    case pb::FieldDescriptor::CPPTYPE_UINT64:
      return true;
    default:
      return false;
  }
}

bool is_quoted_decimal_integer(const pb::FieldDescriptor& field, std::string_view text) {
  const bool is_64 = field.cpp_type() == pb::FieldDescriptor::CPPTYPE_INT64 ||
                     field.cpp_type() == pb::FieldDescriptor::CPPTYPE_UINT64;
  if (!is_64) return false;
  if (!text.empty() && text.front() == '-' &&
      field.cpp_type() == pb::FieldDescriptor::CPPTYPE_INT64)
    text.remove_prefix(1);
  if (text.empty() || (text.front() == '0' && text.size() > 1)) return false;
  for (char c : text)
    if (c < '0' || c > '9') return false;
  return true;
}

class Checker {
 public:
  Checker(std::string_view text, const pb::Descriptor* schema) : text_(text), schema_(schema) {}

  void document() {
    skip_space();
    value(0, Expect{schema_, nullptr});
    skip_space();
    if (pos_ != text_.size()) fail("unexpected '" + excerpt() + "' after the JSON value");
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < pos_ && i < text_.size(); ++i) {
      if (text_[i] == '\n') {
        ++line;
        column = 1;
      } else if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) {
        ++column;
      }
    }
    std::string field;
    for (const auto& part : path_) {
      if (part.empty() || part.front() == '[')
        field += part;
      else
        field += (field.empty() ? "" : ".") + part;
    }
    throw SpecError(field.empty() ? "spec" : field, "line " + std::to_string(line) + ", column " +
                                                        std::to_string(column) + ": " + message);
  }

  std::string excerpt() const {
    std::size_t end = pos_;
    while (end < text_.size() && end - pos_ < 16 && text_[end] != '\n' && text_[end] != ',' &&
           text_[end] != '}' && text_[end] != ']')
      ++end;
    if (end == pos_ && end < text_.size()) ++end;
    return shorten(text_.substr(pos_, end - pos_));
  }

  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return at_end() ? '\0' : text_[pos_]; }

  void skip_space() {
    while (!at_end() && (peek() == ' ' || peek() == '\t' || peek() == '\n' || peek() == '\r'))
      ++pos_;
  }

  void expect_more(const char* what) {
    if (at_end()) fail(std::string("the JSON ends where ") + what + " should follow");
  }

  void value(std::size_t depth, Expect expect) {
    expect_more("a value");
    const char c = peek();
    if (c == '{') return object(depth + 1, expect);
    if (c == '[') return array(depth + 1, expect);
    if (c == '"') {
      const std::size_t start = pos_;
      const std::string text = string();
      if (expect.field && is_number(*expect.field) &&
          !is_quoted_decimal_integer(*expect.field, text)) {
        pos_ = start;
        fail("\"" + shorten(text) + "\" is a string; the field takes a number, not a string " +
             "(write it bare, as a JSON number such as 2.5 or 1e-3)");
      }
      return;
    }
    if (c == '-' || (c >= '0' && c <= '9')) return number();
    for (std::string_view literal : {"true", "false", "null"}) {
      if (text_.substr(pos_, literal.size()) == literal) {
        pos_ += literal.size();
        return;
      }
    }
    const std::string token = excerpt();
    if (token.rfind("NaN", 0) == 0 || token.rfind("Infinity", 0) == 0 || token.rfind("+", 0) == 0)
      fail("'" + token + "' is not a JSON number (a finite decimal such as 2.5 or 1e-3)");
    fail("'" + token + "' is not a JSON value");
  }

  void object(std::size_t depth, Expect expect) {
    if (depth > kMaxJsonDepth) fail("nesting is deeper than " + std::to_string(kMaxJsonDepth));
    const bool is_map = !path_.empty() && path_.back() == "overrides";
    // The schema of what this object holds: a map's value field, or a message's fields.
    const pb::FieldDescriptor* map_value = nullptr;
    const pb::Descriptor* message = expect.message;
    if (expect.field && expect.field->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      if (expect.field->is_map())
        map_value = expect.field->message_type()->map_value();
      else
        message = expect.field->message_type();
    }
    ++pos_;  // '{'
    skip_space();
    if (peek() == '}') {
      ++pos_;
      return;
    }
    std::set<std::string> keys;
    for (;;) {
      skip_space();
      expect_more("a key");
      if (peek() != '"') {
        if (peek() == '}') fail("trailing comma before '}'");
        fail("expected a quoted key, found '" + excerpt() + "'");
      }
      const std::size_t key_start = pos_;
      const std::string key = string();
      const std::string identity = is_map ? key : snake_case(key);
      path_.push_back(shorten(is_map ? key : identity));
      if (!keys.insert(identity).second) {
        pos_ = key_start;
        fail("duplicate key '" + shorten(key) + "' (each field may appear once)");
      }
      skip_space();
      expect_more("':'");
      if (peek() != ':') fail("expected ':' after the key, found '" + excerpt() + "'");
      ++pos_;
      skip_space();
      Expect child;
      if (map_value) {
        child.field = map_value;
      } else if (message) {
        child.field = message->FindFieldByName(identity);
        if (!child.field) child.field = message->FindFieldByCamelcaseName(key);
      }
      value(depth, child);
      path_.pop_back();
      skip_space();
      expect_more("',' or '}'");
      if (peek() == ',') {
        ++pos_;
        continue;
      }
      if (peek() == '}') {
        ++pos_;
        return;
      }
      fail("expected ',' or '}', found '" + excerpt() + "'");
    }
  }

  void array(std::size_t depth, Expect expect) {
    // Each element of a repeated field is one value of that field.
    const Expect element{nullptr,
                         expect.field && expect.field->is_repeated() ? expect.field : nullptr};
    if (depth > kMaxJsonDepth) fail("nesting is deeper than " + std::to_string(kMaxJsonDepth));
    ++pos_;  // '['
    skip_space();
    if (peek() == ']') {
      ++pos_;
      return;
    }
    for (std::size_t index = 0;; ++index) {
      skip_space();
      if (peek() == ']') fail("trailing comma before ']'");
      path_.push_back("[" + std::to_string(index) + "]");
      value(depth, element);
      path_.pop_back();
      skip_space();
      expect_more("',' or ']'");
      if (peek() == ',') {
        ++pos_;
        continue;
      }
      if (peek() == ']') {
        ++pos_;
        return;
      }
      fail("expected ',' or ']', found '" + excerpt() + "'");
    }
  }

  static void append_utf8(std::string& out, std::uint32_t code) {
    if (code < 0x80) {
      out += static_cast<char>(code);
    } else if (code < 0x800) {
      out += static_cast<char>(0xC0 | (code >> 6));
      out += static_cast<char>(0x80 | (code & 0x3F));
    } else if (code < 0x10000) {
      out += static_cast<char>(0xE0 | (code >> 12));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (code >> 18));
      out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code & 0x3F));
    }
  }

  std::uint32_t hex4() {
    std::uint32_t code = 0;
    for (int i = 0; i < 4; ++i) {
      expect_more("four hex digits");
      const char h = peek();
      code <<= 4;
      if (h >= '0' && h <= '9')
        code |= static_cast<std::uint32_t>(h - '0');
      else if (h >= 'a' && h <= 'f')
        code |= static_cast<std::uint32_t>(h - 'a' + 10);
      else if (h >= 'A' && h <= 'F')
        code |= static_cast<std::uint32_t>(h - 'A' + 10);
      else
        fail("'\\u' needs four hex digits");
      ++pos_;
    }
    return code;
  }

  // A string at pos_ (which is '"'); returns its decoded text.
  std::string string() {
    ++pos_;
    std::string out;
    for (;;) {
      if (at_end()) fail("a string is not closed");
      const char c = text_[pos_];
      if (c == '"') {
        ++pos_;
        return out;
      }
      if (static_cast<unsigned char>(c) < 0x20)
        fail("a control character inside a string (escape it)");
      if (c != '\\') {
        out += c;
        ++pos_;
        continue;
      }
      ++pos_;
      expect_more("an escape");
      const char e = text_[pos_++];
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          std::uint32_t code = hex4();
          if (code >= 0xD800 && code <= 0xDBFF && text_.substr(pos_, 2) == "\\u") {
            pos_ += 2;
            const std::uint32_t low = hex4();
            if (low >= 0xDC00 && low <= 0xDFFF)
              code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
          }
          append_utf8(out, code);
          break;
        }
        default:
          --pos_;
          fail(std::string("'\\") + e + "' is not a JSON escape");
      }
    }
  }

  void number() {
    const std::size_t start = pos_;
    if (peek() == '-') ++pos_;
    const auto digits = [&] {
      std::size_t n = 0;
      while (!at_end() && peek() >= '0' && peek() <= '9') ++pos_, ++n;
      return n;
    };
    if (peek() == '0') {
      ++pos_;
      if (!at_end() && peek() >= '0' && peek() <= '9') {
        pos_ = start;
        fail("'" + excerpt() + "' is not a JSON number (no leading zeros)");
      }
    } else if (digits() == 0) {
      pos_ = start;
      fail("'" + excerpt() + "' is not a JSON number");
    }
    if (peek() == '.') {
      ++pos_;
      if (digits() == 0) fail("a digit must follow the decimal point");
    }
    if (peek() == 'e' || peek() == 'E') {
      ++pos_;
      if (peek() == '+' || peek() == '-') ++pos_;
      if (digits() == 0) fail("an exponent needs digits");
    }
    // "0x10", "1.5e3m", "12abc": the number runs on into letters.
    if (!at_end() &&
        (std::isalnum(static_cast<unsigned char>(peek())) || peek() == '.' || peek() == '_')) {
      pos_ = start;
      fail("'" + excerpt() + "' is not a JSON number (a finite decimal such as 2.5 or 1e-3)");
    }
    const std::string_view text = text_.substr(start, pos_ - start);
    // strtod reports overflow as ±HUGE_VAL (underflow is an honest zero); the program never
    // changes the C locale, so '.' is the decimal point.
    const std::string copy(text);
    if (std::isinf(std::strtod(copy.c_str(), nullptr))) {
      pos_ = start;
      fail("the number " + shorten(text) + " is out of the range of a double");
    }
  }

  std::string_view text_;
  const pb::Descriptor* schema_;
  std::size_t pos_ = 0;
  std::vector<std::string> path_;
};

}  // namespace

void check_strict_json(std::string_view json, const google::protobuf::Descriptor* schema) {
  Checker(json, schema).document();
}

}  // namespace fourpop::api
