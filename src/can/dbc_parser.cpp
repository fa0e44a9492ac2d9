// SPDX-License-Identifier: MIT
// DBC parser: a recursive-descent reader over the tokens of dbc_lexer, then a validation
// pass (multiplexing, layout: fit and overlap) once every statement is known, because
// SG_MUL_VAL_, SIG_VALTYPE_ and the VFrameFormat attribute come after the messages.
#include <algorithm>
#include <bitset>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <unordered_set>

#include "dbc_lexer.hpp"
#include "fsd/can/codec.hpp"
#include "fsd/can/dbc.hpp"

namespace fsd::can {

const Signal* Message::find_signal(std::string_view n) const noexcept {
  const int i = signal_index(n);
  return i < 0 ? nullptr : &signals[static_cast<std::size_t>(i)];
}
int Message::signal_index(std::string_view n) const noexcept {
  for (std::size_t i = 0; i < signals.size(); ++i)
    if (signals[i].name == n) return static_cast<int>(i);
  return -1;
}
bool Message::is_multiplexed() const noexcept {
  return std::any_of(signals.begin(), signals.end(), [](const Signal& s) { return s.is_multiplexor; });
}
const Message* Database::find_message(std::string_view n) const noexcept {
  for (const Message& m : messages)
    if (m.name == n) return &m;
  return nullptr;
}
const Message* Database::find_message(std::uint32_t id, bool extended) const noexcept {
  for (const Message& m : messages)
    if (m.id == id && m.extended == extended) return &m;
  return nullptr;
}

namespace {

using detail::DbcError;
using detail::Token;
using detail::TokenKind;

constexpr std::uint32_t kExtendedFlag = 0x80000000u;
constexpr std::uint32_t kIndependentSignalsId = 0xC0000000u;  // VECTOR__INDEPENDENT_SIG_MSG

// Statements fsd does not use; they are skipped up to their ';'.
const std::unordered_set<std::string_view> kSkipped = {
    "BO_TX_BU_", "EV_", "ENVVAR_DATA_", "EV_DATA_", "BA_DEF_REL_", "BA_REL_", "BA_DEF_DEF_REL_",
    "SGTYPE_", "SGTYPE_VAL_", "BA_DEF_SGTYPE_", "BA_SGTYPE_", "SIG_TYPE_REF_", "SIGTYPE_VALTYPE_",
    "CAT_DEF_", "CAT_", "FILTER", "BU_SG_REL_", "BU_EV_REL_", "BU_BO_REL_", "NS_DESC_"};
const std::unordered_set<std::string_view> kKeywords = {
    "VERSION", "NS_", "BS_", "BU_", "BO_", "SG_", "CM_", "BA_DEF_", "BA_DEF_DEF_", "BA_", "VAL_",
    "VAL_TABLE_", "SIG_GROUP_", "SIG_VALTYPE_", "SG_MUL_VAL_", "BO_TX_BU_", "EV_", "ENVVAR_DATA_",
    "EV_DATA_", "BA_DEF_REL_", "BA_REL_", "BA_DEF_DEF_REL_", "SGTYPE_", "SGTYPE_VAL_",
    "BA_DEF_SGTYPE_", "BA_SGTYPE_", "SIG_TYPE_REF_", "SIGTYPE_VALTYPE_", "CAT_DEF_", "CAT_",
    "FILTER", "BU_SG_REL_", "BU_EV_REL_", "BU_BO_REL_", "NS_DESC_"};

class Parser {
 public:
  Parser(std::vector<Token> tokens, bool cp1252, const DbcOptions& options)
      : t_(std::move(tokens)), cp1252_(cp1252), lenient_(options.lenient) {}

  Database run() {
    while (peek().kind != TokenKind::end) statement();
    finish();
    return std::move(db_);
  }

 private:
  // ---- token helpers ---------------------------------------------------------------
  const Token& peek(std::size_t k = 0) const { return t_[std::min(i_ + k, t_.size() - 1)]; }
  const Token& next() {
    const Token& t = t_[i_];
    if (i_ + 1 < t_.size()) ++i_;
    return t;
  }
  [[noreturn]] static void fail(const Token& at, const std::string& msg) {
    throw DbcError(at.line, at.column, msg);
  }
  // A layout problem: an error when strict, a warning saying what was kept when lenient.
  void problem(const Token& at, const std::string& msg, const std::string& kept) {
    if (!lenient_) fail(at, msg);
    warn(at, msg + " (lenient: " + kept + ")");
  }
  bool at_punct(char c) const {
    return peek().kind == TokenKind::punct && peek().text[0] == c;
  }
  bool at_keyword(std::string_view kw) const {
    return peek().kind == TokenKind::identifier && peek().text == kw;
  }
  void expect_punct(char c, const char* context) {
    if (!at_punct(c))
      fail(peek(), std::string("expected '") + c + "' " + context + ", got " + describe(peek()));
    next();
  }
  std::string_view expect_identifier(const char* what) {
    if (peek().kind != TokenKind::identifier)
      fail(peek(), std::string("expected ") + what + ", got " + describe(peek()));
    return next().text;
  }
  std::string expect_string(const char* what) {
    if (peek().kind != TokenKind::string)
      fail(peek(), std::string("expected ") + what + " (a quoted string), got " + describe(peek()));
    return text_of(next().text);
  }
  std::string text_of(std::string_view raw) const {
    std::string s;
    s.reserve(raw.size());
    for (std::size_t k = 0; k < raw.size(); ++k) {
      if (raw[k] == '\\' && k + 1 < raw.size() && (raw[k + 1] == '"' || raw[k + 1] == '\\')) ++k;
      s += raw[k];
    }
    return cp1252_ ? to_utf8(s) : s;
  }
  double expect_number(const char* what) {
    bool negative = false;
    if (at_punct('-') || at_punct('+')) negative = next().text[0] == '-';
    if (peek().kind != TokenKind::number)
      fail(peek(), std::string("expected ") + what + " (a number), got " + describe(peek()));
    const Token& t = next();
    double v = 0.0;
    if (t.text.size() > 2 && (t.text[1] == 'x' || t.text[1] == 'X')) {
      std::uint64_t u = 0;
      const auto r = std::from_chars(t.text.data() + 2, t.text.data() + t.text.size(), u, 16);
      if (r.ec != std::errc() || r.ptr != t.text.data() + t.text.size())
        fail(t, std::string(what) + ": malformed number " + describe(t));
      v = static_cast<double>(u);
    } else {
      const auto r = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
      if (r.ec != std::errc() || r.ptr != t.text.data() + t.text.size() || !std::isfinite(v))
        fail(t, std::string(what) + ": malformed or out-of-range number " + describe(t));
    }
    return negative ? -v : v;
  }
  std::int64_t expect_integer(const char* what, double lo, double hi) {
    const Token& at = peek();
    const double v = expect_number(what);
    if (v != std::floor(v) || v < lo || v > hi) {
      std::ostringstream os;
      os << what << " must be an integer in [" << std::fixed;
      os.precision(0);
      os << lo << ", " << hi << "], got " << v;
      fail(at, os.str());
    }
    return static_cast<std::int64_t>(v);
  }
  std::uint32_t expect_dbc_id(const char* what) {
    return static_cast<std::uint32_t>(expect_integer(what, 0, 4294967295.0));
  }
  void skip_statement() {
    while (peek().kind != TokenKind::end && !at_punct(';')) next();
    if (peek().kind == TokenKind::end) fail(peek(), "missing ';' before end of file");
    next();
  }
  void expect_semicolon(const char* statement) {
    expect_punct(';', (std::string("to end ") + statement).c_str());
  }

  // ---- statements ------------------------------------------------------------------
  void statement() {
    const Token& kw = peek();
    if (kw.kind != TokenKind::identifier) fail(kw, "expected a keyword, got " + describe(kw));
    const std::string_view k = kw.text;
    if (k == "VERSION") {
      next();
      db_.version = expect_string("version");
    } else if (k == "NS_") {
      next();
      expect_punct(':', "after NS_");
      // The NS_ list names keywords; it ends at BS_/BU_ or at a keyword in column 1.
      while (peek().kind == TokenKind::identifier && peek().text != "BS_" &&
             peek().text != "BU_" && peek().text != "BO_" &&
             !(peek().column == 1 && kKeywords.count(peek().text)))
        next();
    } else if (k == "BS_") {
      next();
      expect_punct(':', "after BS_");
      if (peek().kind == TokenKind::number) {
        expect_number("baud rate");
        if (at_punct(':')) {
          next();
          expect_number("BTR1");
          expect_punct(',', "between BTR1 and BTR2");
          expect_number("BTR2");
        }
      }
    } else if (k == "BU_") {
      const std::size_t line = next().line;
      expect_punct(':', "after BU_");
      // Node names end with the line, so a misspelt keyword below is not taken for a node.
      while (peek().kind == TokenKind::identifier && !kKeywords.count(peek().text) && peek().line == line)
        db_.nodes.emplace_back(next().text);
    } else if (k == "VAL_TABLE_") {
      next();
      std::string name(expect_identifier("value table name"));
      db_.value_tables.emplace_back(std::move(name), value_pairs());
    } else if (k == "BO_") {
      message();
    } else if (k == "SG_") {
      fail(kw, "signal outside a message (SG_ must follow its BO_)");
    } else if (k == "CM_") {
      comment();
    } else if (k == "BA_DEF_") {
      attribute_definition();
    } else if (k == "BA_DEF_DEF_") {
      attribute_default();
    } else if (k == "BA_") {
      attribute();
    } else if (k == "VAL_") {
      value_descriptions();
    } else if (k == "SIG_GROUP_") {
      signal_group();
    } else if (k == "SIG_VALTYPE_") {
      signal_value_type();
    } else if (k == "SG_MUL_VAL_") {
      mux_values();
    } else if (kSkipped.count(k)) {
      next();
      skip_statement();
    } else {
      fail(kw, "unknown keyword " + describe(kw));
    }
  }

  ValueDescriptions value_pairs() {
    ValueDescriptions v;
    while (!at_punct(';')) {
      if (peek().kind == TokenKind::end) fail(peek(), "missing ';' after value descriptions");
      const std::int64_t raw = expect_integer("raw value", -9.2e18, 9.2e18);
      v.emplace_back(raw, expect_string("value description"));
    }
    next();
    return v;
  }

  void message() {
    const Token& bo = next();
    Message m;
    m.line = bo.line;
    const Token& id_tok = peek();
    const std::uint32_t dbc_id = expect_dbc_id("message id");
    m.name = std::string(expect_identifier("message name"));
    expect_punct(':', "after the message name");
    const Token& len_tok = peek();
    m.length = static_cast<std::uint8_t>(expect_integer("message length", 0, 64));
    if (!is_valid_fd_length(m.length))
      problem(len_tok,
              "message length " + std::to_string(m.length) +
                  " is not a CAN FD length (0..8, 12, 16, 20, 24, 32, 48, 64)",
              "kept as " + std::to_string(m.length) + " bytes, sent as a " +
                  std::to_string(dlc_to_length(length_to_dlc(m.length))) + "-byte CAN FD frame");
    if (peek().kind == TokenKind::identifier && !kKeywords.count(peek().text) && peek().line == len_tok.line)
      m.transmitter = std::string(next().text);
    while (at_keyword("SG_")) m.signals.push_back(signal(m));
    if (dbc_id == kIndependentSignalsId) return;  // Vector's holder of unassigned signals
    m.extended = (dbc_id & kExtendedFlag) != 0;
    m.id = dbc_id & ~kExtendedFlag;
    if (!m.extended && m.id > kMaxStandardId && m.id <= kMaxExtendedId) {
      problem(id_tok, "standard id " + hex(m.id) + " exceeds 0x7FF (set bit 31 for an extended id)",
              "read as the extended id " + hex(m.id));
      m.extended = true;
    }
    if (!m.extended && m.id > kMaxStandardId)
      fail(id_tok, "standard id " + hex(m.id) + " exceeds 0x7FF and is no extended id either (above 0x1FFFFFFF)");
    if (m.extended && m.id > kMaxExtendedId)
      fail(id_tok, "extended id " + hex(m.id) + " exceeds 0x1FFFFFFF");
    if (db_.find_message(m.name)) fail(bo, "duplicate message name '" + m.name + "'");
    if (db_.find_message(m.id, m.extended)) fail(id_tok, "duplicate message id " + hex(m.id));
    m.fd = m.length > 8;
    db_.messages.push_back(std::move(m));
  }

  static std::string hex(std::uint32_t v) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%X", v);
    return buf;
  }

  Signal signal(const Message& m) {
    const Token& sg = next();
    Signal s;
    s.line = sg.line;
    const Token& name_tok = peek();
    s.name = std::string(expect_identifier("signal name"));
    s.column = name_tok.column;
    if (m.find_signal(s.name)) fail(name_tok, "duplicate signal '" + s.name + "' in " + m.name);
    if (peek().kind == TokenKind::identifier) {
      const Token& mux = next();
      const std::string_view x = mux.text;
      if (x == "M") {
        s.is_multiplexor = true;
      } else if (x.size() >= 2 && x[0] == 'm') {
        std::string_view digits = x.substr(1);
        if (digits.back() == 'M') {
          s.is_multiplexor = true;
          digits.remove_suffix(1);
        }
        std::uint64_t v = 0;
        const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), v);
        if (digits.empty() || r.ec != std::errc() || r.ptr != digits.data() + digits.size())
          fail(mux, "bad multiplexer indicator " + describe(mux) + " (expected M, mN or mNM)");
        s.mux_values.push_back({v, v});
        s.mux_switch = -2;  // resolved in finish()
      } else {
        fail(mux, "bad multiplexer indicator " + describe(mux) + " (expected M, mN or mNM)");
      }
    }
    expect_punct(':', "after the signal name");
    s.start_bit = static_cast<std::uint16_t>(expect_integer("start bit", 0, 511));
    expect_punct('|', "between start bit and length");
    s.length = static_cast<std::uint16_t>(expect_integer("signal length", 1, 64));
    expect_punct('@', "before the byte order");
    const auto o = expect_integer("byte order", 0, 1);
    s.byte_order = o == 1 ? ByteOrder::little_endian : ByteOrder::big_endian;
    if (!at_punct('+') && !at_punct('-'))
      fail(peek(), "expected '+' (unsigned) or '-' (signed), got " + describe(peek()));
    s.is_signed = next().text[0] == '-';
    expect_punct('(', "before factor");
    s.factor = expect_number("factor");
    expect_punct(',', "between factor and offset");
    s.offset = expect_number("offset");
    expect_punct(')', "after offset");
    expect_punct('[', "before minimum");
    s.minimum = expect_number("minimum");
    expect_punct('|', "between minimum and maximum");
    s.maximum = expect_number("maximum");
    expect_punct(']', "after maximum");
    const std::size_t unit_line = peek().line;
    s.unit = expect_string("unit");
    while (peek().kind == TokenKind::identifier && !kKeywords.count(peek().text) && peek().line == unit_line) {
      s.receivers.emplace_back(next().text);
      if (at_punct(',')) next();
    }
    if (s.factor == 0.0) fail(name_tok, "signal '" + s.name + "' has factor 0");
    return s;
  }

  Message* message_by_dbc_id(std::uint32_t dbc_id) {
    const bool ext = (dbc_id & kExtendedFlag) != 0;
    const std::uint32_t id = dbc_id & ~kExtendedFlag;
    // A standard id above 0x7FF became extended (lenient); later statements still name it
    // without bit 31. Strict mode never holds such a message, so this cannot mismatch.
    const bool promoted = !ext && id > kMaxStandardId;
    for (Message& m : db_.messages)
      if (m.id == id && (m.extended == ext || promoted)) return &m;
    return nullptr;
  }
  void warn(const Token& at, std::string msg) {
    db_.warnings.push_back({at.line, at.column, std::move(msg)});
  }
  // The signal a statement refers to; warns (and returns nullptr) when it is unknown.
  Signal* find_signal(const Token& at, std::uint32_t dbc_id, std::string_view sig) {
    if (dbc_id == kIndependentSignalsId) return nullptr;
    Message* m = message_by_dbc_id(dbc_id);
    if (!m) {
      warn(at, "unknown message id " + std::to_string(dbc_id));
      return nullptr;
    }
    const int i = m->signal_index(sig);
    if (i < 0) {
      warn(at, "message " + m->name + " has no signal '" + std::string(sig) + "'");
      return nullptr;
    }
    return &m->signals[static_cast<std::size_t>(i)];
  }

  void comment() {
    const Token& cm = next();
    if (peek().kind == TokenKind::string) {
      db_.comment = expect_string("comment");
    } else {
      const std::string_view kind = expect_identifier("BU_, BO_, SG_ or EV_");
      if (kind == "BU_" || kind == "EV_") {
        expect_identifier("name");
        expect_string("comment");
      } else if (kind == "BO_") {
        const std::uint32_t id = expect_dbc_id("message id");
        std::string text = expect_string("comment");
        if (Message* m = message_by_dbc_id(id)) m->comment = std::move(text);
        else if (id != kIndependentSignalsId) warn(cm, "comment for unknown message id " + std::to_string(id));
      } else if (kind == "SG_") {
        const std::uint32_t id = expect_dbc_id("message id");
        const std::string_view sig = expect_identifier("signal name");
        std::string text = expect_string("comment");
        if (Signal* s = find_signal(cm, id, sig)) s->comment = std::move(text);
      } else {
        fail(t_[i_ - 1], "expected BU_, BO_, SG_ or EV_ after CM_, got '" + std::string(kind) + "'");
      }
    }
    expect_semicolon("CM_");
  }

  AttributeObject attribute_object(std::string_view k) {
    if (k == "BU_") return AttributeObject::node;
    if (k == "BO_") return AttributeObject::message;
    if (k == "SG_") return AttributeObject::signal;
    return AttributeObject::env_var;
  }

  void attribute_definition() {
    next();
    AttributeDefinition d;
    if (peek().kind == TokenKind::identifier) {
      const Token& o = next();
      if (o.text != "BU_" && o.text != "BO_" && o.text != "SG_" && o.text != "EV_")
        fail(o, "expected BU_, BO_, SG_, EV_ or the attribute name, got " + describe(o));
      d.object = attribute_object(o.text);
    }
    d.name = expect_string("attribute name");
    const Token& type = peek();
    const std::string_view ty = expect_identifier("attribute type (INT, HEX, FLOAT, STRING, ENUM)");
    if (ty == "INT" || ty == "HEX" || ty == "FLOAT") {
      d.type = ty == "INT" ? AttributeType::integer : ty == "HEX" ? AttributeType::hex : AttributeType::real;
      if (!at_punct(';')) {
        d.minimum = expect_number("attribute minimum");
        d.maximum = expect_number("attribute maximum");
      }
    } else if (ty == "STRING") {
      d.type = AttributeType::string;
    } else if (ty == "ENUM") {
      d.type = AttributeType::enumeration;
      while (!at_punct(';')) {
        d.enum_values.push_back(expect_string("enum value"));
        if (at_punct(',')) next();
      }
    } else {
      fail(type, "unknown attribute type " + describe(type));
    }
    expect_semicolon("BA_DEF_");
    db_.attribute_definitions.push_back(std::move(d));
  }

  AttributeDefinition* definition(std::string_view name) {
    for (AttributeDefinition& d : db_.attribute_definitions)
      if (d.name == name) return &d;
    return nullptr;
  }

  std::string attribute_value() {
    if (peek().kind == TokenKind::string) return expect_string("attribute value");
    // Keep the number as written (with its sign), so HEX and big INT values stay exact.
    const bool negative = at_punct('-');
    expect_number("attribute value");
    return (negative ? "-" : "") + std::string(t_[i_ - 1].text);
  }

  void attribute_default() {
    const Token& kw = next();
    const std::string name = expect_string("attribute name");
    std::string value = attribute_value();
    expect_semicolon("BA_DEF_DEF_");
    if (AttributeDefinition* d = definition(name)) d->default_value = std::move(value);
    else warn(kw, "default for undefined attribute \"" + name + "\"");
  }

  void attribute() {
    const Token& kw = next();
    Attribute a;
    a.name = expect_string("attribute name");
    if (peek().kind == TokenKind::identifier) {
      const Token& o = next();
      a.object = attribute_object(o.text);
      if (o.text == "BU_" || o.text == "EV_") {
        a.node = std::string(expect_identifier("name"));
      } else if (o.text == "BO_") {
        a.message_id = expect_dbc_id("message id");
      } else if (o.text == "SG_") {
        a.message_id = expect_dbc_id("message id");
        a.signal = std::string(expect_identifier("signal name"));
      } else {
        fail(o, "expected BU_, BO_, SG_ or EV_, got " + describe(o));
      }
    }
    a.value = attribute_value();
    expect_semicolon("BA_");
    if (!definition(a.name)) warn(kw, "value for undefined attribute \"" + a.name + "\"");
    db_.attributes.push_back(std::move(a));
  }

  void value_descriptions() {
    const Token& kw = next();
    if (peek().kind == TokenKind::identifier) {  // environment variable: not used
      next();
      value_pairs();
      return;
    }
    const std::uint32_t id = expect_dbc_id("message id");
    const std::string_view sig = expect_identifier("signal name");
    ValueDescriptions v = value_pairs();
    if (Signal* s = find_signal(kw, id, sig)) s->values = std::move(v);
  }

  void signal_group() {
    next();
    SignalGroup g;
    g.message_id = expect_dbc_id("message id");
    g.name = std::string(expect_identifier("signal group name"));
    g.repetitions = static_cast<std::uint32_t>(expect_integer("repetitions", 0, 4294967295.0));
    expect_punct(':', "after the repetitions");
    while (peek().kind == TokenKind::identifier) {
      g.signals.emplace_back(next().text);
      if (at_punct(',')) next();
    }
    expect_semicolon("SIG_GROUP_");
    db_.signal_groups.push_back(std::move(g));
  }

  void signal_value_type() {
    const Token& kw = next();
    const std::uint32_t id = expect_dbc_id("message id");
    const std::string_view sig = expect_identifier("signal name");
    if (at_punct(':')) next();
    const Token& at = peek();
    const auto type = expect_integer("value type (0 integer, 1 float, 2 double)", 0, 2);
    expect_semicolon("SIG_VALTYPE_");
    if (Signal* s = find_signal(kw, id, sig)) {
      s->value_type = type == 0 ? ValueType::integer : type == 1 ? ValueType::float32 : ValueType::float64;
      const unsigned want = type == 1 ? 32 : 64;
      if (type != 0 && s->length != want)
        fail(at, "signal '" + s->name + "' is a " + (type == 1 ? "float" : "double") + " but has " +
                     std::to_string(s->length) + " bits (need " + std::to_string(want) + ")");
    }
  }

  void mux_values() {
    const Token& kw = next();
    const std::uint32_t id = expect_dbc_id("message id");
    const std::string_view sig = expect_identifier("signal name");
    const Token& sw_tok = peek();
    const std::string_view sw = expect_identifier("multiplexor name");
    std::vector<MuxRange> ranges;
    while (!at_punct(';')) {
      MuxRange r;
      r.low = static_cast<std::uint64_t>(expect_integer("range start", 0, 9.2e18));
      expect_punct('-', "in the range");
      const Token& hi = peek();
      r.high = static_cast<std::uint64_t>(expect_integer("range end", 0, 9.2e18));
      if (r.high < r.low) fail(hi, "range end below its start");
      ranges.push_back(r);
      if (at_punct(',')) next();
      else if (!at_punct(';')) fail(peek(), "expected ',' or ';' after a range, got " + describe(peek()));
    }
    next();
    Signal* s = find_signal(kw, id, sig);
    if (!s) return;
    Message* m = message_by_dbc_id(id);
    const int sw_index = m->signal_index(sw);
    if (sw_index < 0) fail(sw_tok, "message " + m->name + " has no multiplexor '" + std::string(sw) + "'");
    if (!m->signals[static_cast<std::size_t>(sw_index)].is_multiplexor)
      fail(sw_tok, "'" + std::string(sw) + "' is not a multiplexor (M or mNM)");
    if (&m->signals[static_cast<std::size_t>(sw_index)] == s) fail(sw_tok, "a signal cannot multiplex itself");
    s->mux_switch = sw_index;
    s->mux_values = std::move(ranges);
  }

  // ---- validation ------------------------------------------------------------------
  static bool may_coexist(const Signal& a, const Signal& b) {
    if (a.mux_switch < 0 || b.mux_switch < 0) return true;
    if (a.mux_switch != b.mux_switch) return false;  // exclusive branches are not checked
    for (const MuxRange& x : a.mux_values)
      for (const MuxRange& y : b.mux_values)
        if (x.low <= y.high && y.low <= x.high) return true;
    return false;
  }

  void finish() {
    for (Message& m : db_.messages) {
      const auto at = [](const Signal& s) { return Token{TokenKind::identifier, {}, s.line, s.column}; };
      // Plain multiplexing: "mN" without SG_MUL_VAL_ is selected by the message's one "M".
      int plain = -1, plain_count = 0;
      for (std::size_t k = 0; k < m.signals.size(); ++k)
        if (m.signals[k].is_multiplexor && m.signals[k].mux_switch == -1) {
          plain = static_cast<int>(k);
          ++plain_count;
        }
      for (Signal& s : m.signals) {
        if (s.mux_switch != -2) continue;
        if (plain_count == 0) fail(at(s), "multiplexed signal '" + s.name + "' but message " + m.name + " has no multiplexor");
        if (plain_count > 1)
          fail(at(s), "message " + m.name + " has several multiplexors; signal '" + s.name + "' needs SG_MUL_VAL_");
        s.mux_switch = plain;
      }
      // Switch chains must end (no cycles through SG_MUL_VAL_).
      for (const Signal& s : m.signals) {
        int sw = s.mux_switch;
        std::size_t depth = 0;
        while (sw >= 0) {
          if (++depth > m.signals.size()) fail(at(s), "multiplexing of signal '" + s.name + "' forms a cycle");
          sw = m.signals[static_cast<std::size_t>(sw)].mux_switch;
        }
      }
      // Layout: every bit inside the message; no two coexisting signals share a bit.
      std::vector<std::bitset<kMaxFdLength * 8>> occupied(m.signals.size());
      std::vector<std::uint16_t> bits;
      for (std::size_t k = 0; k < m.signals.size(); ++k) {
        const Signal& s = m.signals[k];
        if (!signal_bits(s, m.length, &bits)) {
          problem(at(s),
                  "signal '" + s.name + "' (start bit " + std::to_string(s.start_bit) + ", " +
                      std::to_string(s.length) + " bits) does not fit the " + std::to_string(m.length) +
                      "-byte message " + m.name,
                  "decoded only from frames long enough to hold it");
          continue;
        }
        for (std::uint16_t b : bits) occupied[k].set(b);
        for (std::size_t j = 0; j < k; ++j)
          if ((occupied[j] & occupied[k]).any() && may_coexist(m.signals[j], s)) {
            problem(at(s), "signal '" + s.name + "' overlaps signal '" + m.signals[j].name + "' in " + m.name,
                    "both decoded from the shared bits");
            break;
          }
      }
    }
    if (db_.messages.empty())
      problem(peek(), "no messages (BO_) in the file: nothing to decode", "loaded without messages");
    // CAN FD from the VFrameFormat attribute (an enum whose FD entries end in "CAN_FD").
    if (const AttributeDefinition* d = definition("VFrameFormat")) {
      for (const Attribute& a : db_.attributes) {
        if (a.name != "VFrameFormat" || a.object != AttributeObject::message) continue;
        Message* m = message_by_dbc_id(a.message_id);
        if (!m) continue;
        std::string value = a.value;
        std::size_t idx = 0;
        const auto r = std::from_chars(value.data(), value.data() + value.size(), idx);
        if (d->type == AttributeType::enumeration && r.ec == std::errc() && idx < d->enum_values.size())
          value = d->enum_values[idx];
        if (value.find("FD") != std::string::npos) m->fd = true;
      }
    }
  }

  std::vector<Token> t_;
  std::size_t i_ = 0;
  bool cp1252_;
  bool lenient_;
  Database db_;
};

}  // namespace

bool signal_bits(const Signal& s, std::size_t length_bytes, std::vector<std::uint16_t>* bits) {
  bits->clear();
  const std::size_t total = length_bytes * 8;
  if (s.length == 0 || s.length > 64) return false;
  unsigned pos = s.start_bit;
  if (s.byte_order == ByteOrder::little_endian) {
    if (pos + s.length > total) return false;
    for (unsigned i = 0; i < s.length; ++i) bits->push_back(static_cast<std::uint16_t>(pos + i));
    return true;
  }
  // Motorola: walk from the MSB; collect, then reverse to LSB-first order.
  for (unsigned i = 0; i < s.length; ++i) {
    if (pos >= total) return false;
    bits->push_back(static_cast<std::uint16_t>(pos));
    pos = (pos % 8u == 0) ? pos + 15u : pos - 1u;
  }
  std::reverse(bits->begin(), bits->end());
  return true;
}

Expected<Database> parse_dbc(std::string_view text, std::string_view source_name, TextError* error,
                             const DbcOptions& options) {
  try {
    Parser p(detail::tokenize_dbc(text), !is_valid_utf8(text), options);
    return p.run();
  } catch (const DbcError& e) {
    TextError te{e.line, e.column, e.what()};
    if (error) *error = te;
    return Status(StatusCode::parse_error, te.to_string(source_name));
  }
}

Expected<Database> read_dbc_file(const std::string& path, TextError* error, const DbcOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = {0, 0, "cannot open file"};
    return Status(StatusCode::not_found, path + ": cannot open file");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_dbc(ss.str(), path, error, options);
}

}  // namespace fsd::can
