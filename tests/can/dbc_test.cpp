// SPDX-License-Identifier: MIT
// DBC parser: the car's database, the features real files use, and line:column errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "source_dir.hpp"
#include "data_path.hpp"
#include "fsd/can/codec.hpp"
#include "fsd/can/dbc.hpp"

namespace fsd::can {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Dbc, CarDatabase) {
  auto r = read_dbc_file(fsd::testing::data_path("can/fsd.dbc").string());
  ASSERT_TRUE(r) << r.error().message();
  const Database& db = *r;
  EXPECT_TRUE(db.warnings.empty());
  EXPECT_EQ(db.version, "fsd 0.1");
  EXPECT_EQ(db.messages.size(), 14u);
  EXPECT_EQ(db.nodes.size(), 8u);
  const Message* gss = db.find_message("GSS_Velocity");
  ASSERT_NE(gss, nullptr);
  EXPECT_EQ(gss->id, 0x100u);
  const Signal* vx = gss->find_signal("GSS_Vx");
  ASSERT_NE(vx, nullptr);
  EXPECT_EQ(vx->byte_order, ByteOrder::big_endian);
  EXPECT_TRUE(vx->is_signed);
  EXPECT_DOUBLE_EQ(vx->factor, 0.01);
  EXPECT_EQ(vx->unit, "m/s");
  EXPECT_EQ(vx->receivers, std::vector<std::string>{"DCU"});
  EXPECT_NE(vx->comment.find("Longitudinal"), std::string::npos);
  const Message* pos = db.find_message(0x18FF0120u, true);
  ASSERT_NE(pos, nullptr);
  EXPECT_EQ(pos->name, "GNSS_Position");
  EXPECT_FALSE(pos->fd);
  EXPECT_DOUBLE_EQ(pos->signals[0].factor, 1e-7);
  const Signal* as = db.find_message("AS_Status")->find_signal("AS_State");
  ASSERT_EQ(as->values.size(), 5u);
  EXPECT_EQ(value_name(*as, 3), "AS_DRIVING");
  EXPECT_EQ(db.signal_groups.size(), 2u);
  EXPECT_EQ(db.attribute_definitions.size(), 4u);
  const Message* diag = db.find_message("DCU_Diagnostics");
  EXPECT_TRUE(diag->is_multiplexed());
  EXPECT_EQ(diag->signals[1].mux_switch, 0);
  for (const char* name : {"RES_Status", "ASMS_EBS_Status", "IMU_Acceleration", "IMU_Rate", "GNSS_Fix",
                           "GNSS_Heading", "GNSS_Velocity", "Steering_Command", "Steering_Feedback",
                           "Torque_Request"})
    EXPECT_NE(db.find_message(name), nullptr) << name;
}

// What real projects' files contain, in one file: CRLF line ends, cp1252 text, a long NS_
// block, BS_ with a baud rate, attributes of every kind, value tables, signal groups,
// float signals, extended ids, CAN FD, extended multiplexing and Vector's holder message.
const char* kRealWorld =
    "VERSION \"\"\r\n\r\nNS_ : \r\n\tNS_DESC_\r\n\tCM_\r\n\tBA_DEF_\r\n\tBA_\r\n\tVAL_\r\n\tCAT_DEF_\r\n"
    "\tCAT_\r\n\tFILTER\r\n\tBA_DEF_DEF_\r\n\tEV_DATA_\r\n\tENVVAR_DATA_\r\n\tSGTYPE_\r\n\tSGTYPE_VAL_\r\n"
    "\tBA_DEF_SGTYPE_\r\n\tBA_SGTYPE_\r\n\tSIG_TYPE_REF_\r\n\tVAL_TABLE_\r\n\tSIG_GROUP_\r\n"
    "\tSIG_VALTYPE_\r\n\tSIGTYPE_VALTYPE_\r\n\tBO_TX_BU_\r\n\tBA_DEF_REL_\r\n\tBA_REL_\r\n"
    "\tBA_DEF_DEF_REL_\r\n\tBU_SG_REL_\r\n\tBU_EV_REL_\r\n\tBU_BO_REL_\r\n\tSG_MUL_VAL_\r\n\r\n"
    "BS_: 500 : 12,34\r\n\r\nBU_: ECU1 ECU2 Gateway\r\n"
    "VAL_TABLE_ OnOff 1 \"On\" 0 \"Off\" ;\r\n\r\n"
    "BO_ 100 Temperatures: 8 ECU1\r\n"
    " SG_ Oil_Temp : 0|8@1+ (1,-40) [-40|215] \"\xB0" "C\" ECU2,Gateway\r\n"
    " SG_ Ratio : 32|32@1- (1,0) [0|0] \"\" Vector__XXX\r\n\r\n"
    "BO_ 2147484672 ExtendedOne: 8 ECU2\r\n"
    " SG_ Counter : 7|4@0+ (1,0) [0|15] \"\"  ECU1\r\n\r\n"
    "BO_ 200 FdFrame: 64 Gateway\r\n"
    " SG_ Wide : 0|64@1+ (1,0) [0|0] \"\" ECU1\r\n"
    " SG_ Last : 504|8@1+ (1,0) [0|0] \"\" ECU1\r\n\r\n"
    "BO_ 201 FdShort: 8 Gateway\r\n SG_ X : 0|8@1+ (1,0) [0|0] \"\" ECU1\r\n\r\n"
    "BO_ 300 ExtMux: 8 ECU1\r\n"
    " SG_ Mode M : 0|4@1+ (1,0) [0|0] \"\" ECU2\r\n"
    " SG_ Sub m1M : 4|4@1+ (1,0) [0|0] \"\" ECU2\r\n"
    " SG_ A m2 : 8|8@1+ (1,0) [0|0] \"\" ECU2\r\n"
    " SG_ B m3 : 8|16@1+ (1,0) [0|0] \"\" ECU2\r\n"
    " SG_ C m0 : 8|8@1+ (1,0) [0|0] \"\" ECU2\r\n\r\n"
    "BO_ 3221225472 VECTOR__INDEPENDENT_SIG_MSG: 0 Vector__XXX\r\n"
    " SG_ Orphan : 0|8@1+ (1,0) [0|0] \"\" Vector__XXX\r\n\r\n"
    "BO_TX_BU_ 100 : ECU1,Gateway;\r\n"
    "EV_ EnvVar: 0 [0|1] \"\" 0 1 DUMMY_NODE_VECTOR0 Vector__XXX;\r\n\r\n"
    "CM_ \"Netzwerk f\xFCr Tests \x80\";\r\n"
    "CM_ BU_ ECU1 \"Engine\";\r\n"
    "CM_ BO_ 100 \"Two lines\r\nof comment with \\\"quotes\\\"\";\r\n"
    "CM_ SG_ 100 Oil_Temp \"\xD6ltemperatur\";\r\n"
    "CM_ SG_ 100 Gone \"stale comment\";\r\n"
    "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;\r\n"
    "BA_DEF_ BO_ \"GenMsgSendType\" ENUM \"Cyclic\",\"NotUsed\";\r\n"
    "BA_DEF_ SG_ \"GenSigStartValue\" FLOAT -1e+10 1E10;\r\n"
    "BA_DEF_ BU_ \"NodeAddress\" HEX 0 255;\r\n"
    "BA_DEF_ \"DBName\" STRING ;\r\n"
    "BA_DEF_ BO_ \"VFrameFormat\" ENUM \"StandardCAN\",\"ExtendedCAN\",\"StandardCAN_FD\";\r\n"
    "BA_DEF_REL_ BU_SG_REL_ \"GenSigTimeoutTime\" INT 0 65535;\r\n"
    "BA_DEF_DEF_ \"GenMsgCycleTime\" 100;\r\nBA_DEF_DEF_ \"GenSigStartValue\" -0.5;\r\n"
    "BA_DEF_DEF_ \"DBName\" \"\";\r\nBA_DEF_DEF_REL_ \"GenSigTimeoutTime\" 0;\r\n"
    "BA_ \"DBName\" \"Test\";\r\nBA_ \"GenMsgCycleTime\" BO_ 100 10;\r\n"
    "BA_ \"NodeAddress\" BU_ ECU1 16;\r\nBA_ \"GenSigStartValue\" SG_ 100 Oil_Temp -40;\r\n"
    "BA_ \"VFrameFormat\" BO_ 201 2;\r\n"
    "BA_REL_ \"GenSigTimeoutTime\" BU_SG_REL_ ECU2 SG_ 100 Oil_Temp 500;\r\n"
    "VAL_ 100 Oil_Temp 255 \"Invalid\" ;\r\nVAL_ EnvVar 0 \"Off\" 1 \"On\";\r\n"
    "SIG_GROUP_ 300 Group1 1 : Mode Sub A;\r\n"
    "SIG_VALTYPE_ 100 Ratio : 1;\r\n"
    "SG_MUL_VAL_ 300 Sub Mode 1-1;\r\n"
    "SG_MUL_VAL_ 300 A Sub 2-2;\r\n"
    "SG_MUL_VAL_ 300 B Sub 3-3, 5-7;\r\n"
    "SG_MUL_VAL_ 300 C Mode 0-0;\r\n";

TEST(Dbc, RealWorldFeatures) {
  TextError err;
  auto r = parse_dbc(kRealWorld, "real.dbc", &err);
  ASSERT_TRUE(r) << r.error().message();
  const Database& db = *r;
  EXPECT_EQ(db.nodes, (std::vector<std::string>{"ECU1", "ECU2", "Gateway"}));
  EXPECT_EQ(db.messages.size(), 5u);  // the independent-signals holder is dropped
  EXPECT_EQ(db.comment, "Netzwerk f\xC3\xBCr Tests \xE2\x82\xAC");  // cp1252 -> UTF-8
  const Message& t = *db.find_message("Temperatures");
  EXPECT_EQ(t.signals[0].unit, "\xC2\xB0" "C");
  EXPECT_EQ(t.signals[0].comment, "\xC3\x96ltemperatur");
  EXPECT_EQ(t.signals[0].receivers, (std::vector<std::string>{"ECU2", "Gateway"}));
  EXPECT_DOUBLE_EQ(t.signals[0].offset, -40.0);
  EXPECT_EQ(t.signals[0].values.size(), 1u);
  EXPECT_EQ(t.signals[1].value_type, ValueType::float32);
  EXPECT_EQ(t.comment, "Two lines\r\nof comment with \"quotes\"");
  ASSERT_EQ(db.warnings.size(), 1u);  // the stale comment
  EXPECT_EQ(db.warnings[0].line, 70u);  // counted in the literal above
  const Message* ext = db.find_message(1024, true);
  ASSERT_NE(ext, nullptr);
  EXPECT_EQ(ext->name, "ExtendedOne");
  const Message& fd = *db.find_message("FdFrame");
  EXPECT_TRUE(fd.fd);
  EXPECT_EQ(fd.length, 64);
  EXPECT_TRUE(db.find_message("FdShort")->fd);  // from VFrameFormat
  EXPECT_FALSE(t.fd);
  ASSERT_EQ(db.value_tables.size(), 1u);
  EXPECT_EQ(db.value_tables[0].second.size(), 2u);
  EXPECT_EQ(db.attribute_definitions.size(), 6u);
  EXPECT_EQ(db.signal_groups.at(0).signals.size(), 3u);
  const AttributeDefinition* start = nullptr;
  for (const auto& d : db.attribute_definitions)
    if (d.name == "GenSigStartValue") start = &d;
  ASSERT_NE(start, nullptr);
  EXPECT_EQ(start->default_value.value_or(""), "-0.5");
  EXPECT_DOUBLE_EQ(start->minimum, -1e10);

  // Extended multiplexing: Mode selects Sub (1) or C (0); Sub selects A (2) or B (3, 5..7).
  const Message& mux = *db.find_message("ExtMux");
  const auto names = [&](std::uint8_t b0, std::uint8_t b1 = 0x11) {
    Frame f;
    f.id = mux.id;
    f.length = 8;
    f.data[0] = b0;
    f.data[1] = b1;
    std::vector<SignalValue> out;
    EXPECT_TRUE(decode_message(mux, f, &out).ok());
    std::string s;
    for (const auto& v : out) s += mux.signals[static_cast<std::size_t>(v.signal)].name + " ";
    return s;
  };
  EXPECT_EQ(names(0x21), "Mode Sub A ");
  EXPECT_EQ(names(0x31), "Mode Sub B ");
  EXPECT_EQ(names(0x61), "Mode Sub B ");
  EXPECT_EQ(names(0x41), "Mode Sub ");
  EXPECT_EQ(names(0x30), "Mode C ");
  EXPECT_EQ(names(0x32), "Mode ");
}

struct BadCase {
  const char* text;
  std::size_t line, column;
  const char* contains;
};

TEST(Dbc, ErrorsCarryLineAndColumn) {
  const std::string head = "VERSION \"\"\nBU_: A\n";  // two lines
  const BadCase cases[] = {
      {"BO_ 1 M: 2 A\n SG_ S : 10|8@1+ (1,0) [0|0] \"\" A\n", 4, 6, "does not fit the 2-byte message M"},
      {"BO_ 1 M: 8 A\n SG_ S : 7|16@0+ (1,0) [0|0] \"\" A\n SG_ T : 8|8@1+ (1,0) [0|0] \"\" A\n", 5, 6,
       "overlaps signal 'S'"},
      {"BO_ 1 M: 8 A\n SG_ S : 0|8@2+ (1,0) [0|0] \"\" A\n", 4, 14, "byte order"},
      {"BO_ 1 M 8 A\n", 3, 9, "expected ':' after the message name"},
      {"BO_ 1 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"unit A\n", 4, 29, "unterminated string"},
      {"BOO_ 1 M: 8 A\n", 3, 1, "unknown keyword 'BOO_'"},
      {" SG_ S : 0|8@1+ (1,0) [0|0] \"\" A\n", 3, 2, "signal outside a message"},
      {"BO_ 1 M: 9 A\n", 3, 10, "not a CAN FD length"},
      {"BO_ 2048 M: 8 A\n", 3, 5, "exceeds 0x7FF"},
      {"BO_ 1 M: 8 A\nBO_ 1 N: 8 A\n", 4, 5, "duplicate message id"},
      {"BO_ 1 M: 8 A\n SG_ S m1 : 0|8@1+ (1,0) [0|0] \"\" A\n", 4, 6, "has no multiplexor"},
      {"BO_ 1 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" A\n SG_ S : 8|8@1+ (1,0) [0|0] \"\" A\n", 5, 6,
       "duplicate signal 'S'"},
      {"BO_ 1 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" A\nSIG_VALTYPE_ 1 S : 1;\n", 5, 20, "float"},
      {"BO_ 1 M: 8 A\n SG_ S M : 0|8@1+ (1,0) [0|0] \"\" A\n SG_ T : 8|8@1+ (1,0) [0|0] \"\" A\n"
       "SG_MUL_VAL_ 1 T Q 1-1;\n", 6, 17, "no multiplexor 'Q'"},
      {"BO_ 1 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" A\nCM_ SG_ 1 S \"x\"\n", 6, 1, "';' to end CM_"},
      {"BO_ 1 M: 8 A\n SG_ S : 0|65@1+ (1,0) [0|0] \"\" A\n", 4, 12, "signal length"},
      {"BO_ 1 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|1e999] \"\" A\n", 4, 26, "out-of-range number"},
      {"BO_ 1 M: 8 A\n SG_ S : 0|8@1+ (0,0) [0|0] \"\" A\n", 4, 6, "factor 0"},
      {"BO_ 1 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" A\nVAL_ 1 S 1e19 \"x\";\n", 5, 10,
       "raw value must be an integer"},
      {"BO_ 1 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" A\n\x01", 5, 1, "unexpected character 0x01"},
  };
  for (const BadCase& c : cases) {
    TextError err;
    auto r = parse_dbc(head + c.text, "bad.dbc", &err);
    ASSERT_FALSE(r) << c.text;
    EXPECT_EQ(err.line, c.line) << c.text << "\n" << err.message;
    EXPECT_EQ(err.column, c.column) << c.text << "\n" << err.message;
    EXPECT_NE(err.message.find(c.contains), std::string::npos) << err.message;
    EXPECT_EQ(r.error().message().rfind("bad.dbc:" + std::to_string(c.line) + ":", 0), 0u) << r.error().message();
  }
}

// Vendor files that cantools' non-strict mode loads (its Message(strict=False) skips the
// overlap and fit checks and takes any length): strict refuses each with its position,
// lenient loads it with one warning at that position, and the frames decode as the
// layout says (values worked out by hand from the bytes).
struct LenientCase {
  const char* text;
  std::size_t line, column;
  const char* strict_error;
  const char* warning;
};

TEST(Dbc, LenientLoadsWhatStrictRefusesWithAWarningAtThePosition) {
  const std::string head = "VERSION \"\"\nBU_: A\n";  // two lines
  const LenientCase cases[] = {
      {"BO_ 2365 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" A\n", 3, 5, "exceeds 0x7FF",
       "read as the extended id 0x93D"},
      {"BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" A\n SG_ T : 4|8@1+ (1,0) [0|0] \"\" A\n", 5, 6,
       "overlaps signal 'S'", "both decoded from the shared bits"},
      {"BO_ 100 M: 10 A\n SG_ S : 72|8@1+ (1,0) [0|0] \"\" A\n", 3, 12, "not a CAN FD length",
       "kept as 10 bytes, sent as a 12-byte CAN FD frame"},
      {"BO_ 1 M: 1 A\n SG_ S : 8|1@1+ (1,0) [0|1] \"\" A\n", 4, 6, "does not fit the 1-byte message M",
       "decoded only from frames long enough"},
  };
  for (const LenientCase& c : cases) {
    TextError err;
    auto strict = parse_dbc(head + c.text, "v.dbc", &err);
    ASSERT_FALSE(strict) << c.text;
    EXPECT_EQ(err.line, c.line) << err.message;
    EXPECT_EQ(err.column, c.column) << err.message;
    EXPECT_NE(err.message.find(c.strict_error), std::string::npos) << err.message;

    auto lenient = parse_dbc(head + c.text, "v.dbc", nullptr, DbcOptions{.lenient = true});
    ASSERT_TRUE(lenient) << lenient.error().message();
    ASSERT_EQ(lenient->messages.size(), 1u);
    ASSERT_EQ(lenient->warnings.size(), 1u) << c.text;
    EXPECT_EQ(lenient->warnings[0].line, c.line);
    EXPECT_EQ(lenient->warnings[0].column, c.column);
    EXPECT_NE(lenient->warnings[0].message.find(c.strict_error), std::string::npos) << lenient->warnings[0].message;
    EXPECT_NE(lenient->warnings[0].message.find(c.warning), std::string::npos) << lenient->warnings[0].message;
  }
}

Frame frame_of(std::uint32_t id, bool extended, std::initializer_list<std::uint8_t> bytes, bool fd = false) {
  Frame f;
  f.id = id;
  f.extended = extended;
  f.fd = fd;
  f.length = static_cast<std::uint8_t>(bytes.size());
  std::copy(bytes.begin(), bytes.end(), f.data.begin());
  return f;
}

std::vector<std::pair<std::string, double>> decoded(const Message& m, const Frame& f) {
  std::vector<SignalValue> out;
  std::vector<std::pair<std::string, double>> named;
  if (!decode_message(m, f, &out).ok()) return {{"<error>", 0.0}};
  for (const SignalValue& v : out) named.emplace_back(m.signals[static_cast<std::size_t>(v.signal)].name, v.physical);
  return named;
}
using Named = std::vector<std::pair<std::string, double>>;

TEST(Dbc, LenientStandardIdAboveTheRangeIsTheExtendedIdEverywhere) {
  // Later statements name the message by the id as written (without bit 31).
  const char* text =
      "BU_: A\nBO_ 419361024 EEC1: 8 A\n SG_ Speed : 24|16@1+ (0.125,0) [0|8031.875] \"rpm\" A\n"
      "CM_ BO_ 419361024 \"engine\";\nCM_ SG_ 419361024 Speed \"shaft\";\n"
      "VAL_ 419361024 Speed 65535 \"n/a\" ;\n";
  auto db = parse_dbc(text, "j1939.dbc", nullptr, DbcOptions{.lenient = true});
  ASSERT_TRUE(db) << db.error().message();
  ASSERT_EQ(db->warnings.size(), 1u);  // the id; the comments and values found their message
  const Message* m = db->find_message(0x18FEF100u, true);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->comment, "engine");
  EXPECT_EQ(m->signals[0].comment, "shaft");
  EXPECT_EQ(value_name(m->signals[0], 65535), "n/a");
  // 0x1F40 * 0.125 = 1000 rpm.
  EXPECT_EQ(decoded(*m, frame_of(0x18FEF100u, true, {0, 0, 0, 0x40, 0x1F, 0, 0, 0})), (Named{{"Speed", 1000.0}}));
  // Above 29 bits it is no CAN id at all, in either mode.
  EXPECT_FALSE(parse_dbc("BU_: A\nBO_ 1073741824 M: 8 A\n", "x.dbc", nullptr, DbcOptions{.lenient = true}));
}

TEST(Dbc, LenientLayoutsDecodeAndEncodeWithinTheFrame) {
  const DbcOptions lenient{.lenient = true};
  auto overlap = parse_dbc("BU_: A\nBO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" A\n SG_ T : 4|8@1+ (1,0) [0|0] \"\" A\n",
                           "o.dbc", nullptr, lenient);
  ASSERT_TRUE(overlap) << overlap.error().message();
  // S = 0xAB; T = bits 4..11 = 0xA | 0xD << 4 = 0xDA.
  EXPECT_EQ(decoded(overlap->messages[0], frame_of(100, false, {0xAB, 0xCD, 0, 0, 0, 0, 0, 0})),
            (Named{{"S", 171.0}, {"T", 218.0}}));

  auto ten = parse_dbc("BU_: A\nBO_ 100 M: 10 A\n SG_ S : 72|8@1+ (1,0) [0|0] \"\" A\n", "t.dbc", nullptr, lenient);
  ASSERT_TRUE(ten) << ten.error().message();
  const Message& m10 = ten->messages[0];
  EXPECT_EQ(m10.length, 10);
  EXPECT_TRUE(m10.fd);
  const NamedValue s5[] = {{"S", 5.0}};
  auto f = encode_message(m10, s5);
  ASSERT_TRUE(f) << f.error().message();
  EXPECT_TRUE(is_valid(*f));
  EXPECT_EQ(f->length, 12);  // the next CAN FD length, zero padded
  EXPECT_EQ(f->data[9], 5);
  EXPECT_EQ(decoded(m10, *f), (Named{{"S", 5.0}}));
  EXPECT_EQ(decoded(m10, frame_of(100, false, {1, 2, 3, 4, 5, 6, 7, 8})), (Named{{"<error>", 0.0}}));  // too short

  // A signal past the end (cantools' bad_message_length.dbc) and a Motorola one past byte 63.
  auto past = parse_dbc("BU_: A\nBO_ 1 M: 1 A\n SG_ S : 8|1@1+ (1,0) [0|1] \"\" A\n"
                        "BO_ 2 W: 64 A\n SG_ Wide : 507|64@0+ (1,0) [0|0] \"\" A\n SG_ Ok : 0|8@1+ (1,0) [0|0] \"\" A\n",
                        "p.dbc", nullptr, lenient);
  ASSERT_TRUE(past) << past.error().message();
  EXPECT_EQ(past->warnings.size(), 2u);
  const Message& m1 = *past->find_message("M");
  EXPECT_EQ(decoded(m1, frame_of(1, false, {0xFF})), Named{});            // S lies past the frame
  EXPECT_EQ(decoded(m1, frame_of(1, false, {0x00, 0x01})), (Named{{"S", 1.0}}));  // a longer frame holds it
  const NamedValue s1[] = {{"S", 1.0}};
  auto refused = encode_message(m1, s1);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message().find("does not fit the 1-byte message M"), std::string::npos);
  Frame full;
  full.id = 2;
  full.fd = true;
  full.length = 64;
  full.data.fill(0x11);
  EXPECT_EQ(decoded(*past->find_message("W"), full), (Named{{"Ok", 17.0}}));  // Wide is never read
}

TEST(Dbc, EmptyFileIsAnErrorWhenStrictAndAWarningWhenLenient) {
  for (const std::string& text : {std::string(), std::string("VERSION \"\"\nBU_: A\n"),
                                 std::string("BO_ 3221225472 VECTOR__INDEPENDENT_SIG_MSG: 0 Vector__XXX\n")}) {
    TextError err;
    auto strict = parse_dbc(text, "e.dbc", &err);
    ASSERT_FALSE(strict) << text;
    const std::size_t lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
    EXPECT_EQ(err.line, lines);  // the end of the file, where a message was still missing
    EXPECT_EQ(err.column, 1u);
    EXPECT_NE(err.message.find("no messages"), std::string::npos) << err.message;
    auto lenient = parse_dbc(text, "e.dbc", nullptr, DbcOptions{.lenient = true});
    ASSERT_TRUE(lenient) << lenient.error().message();
    EXPECT_TRUE(lenient->messages.empty());
    ASSERT_EQ(lenient->warnings.size(), 1u);
    EXPECT_NE(lenient->warnings[0].message.find("no messages"), std::string::npos);
  }
}

// signal_fits is signal_bits' answer without the bit list, for every start, length and order.
TEST(Dbc, SignalFitsAgreesWithSignalBits) {
  std::vector<std::uint16_t> bits;
  int fitting = 0;
  for (ByteOrder order : {ByteOrder::little_endian, ByteOrder::big_endian})
    for (std::size_t bytes : {0u, 1u, 2u, 3u, 8u, 12u, 64u})
      for (unsigned start = 0; start < 512; ++start)
        for (unsigned len = 1; len <= 64; ++len) {
          Signal s;
          s.byte_order = order;
          s.start_bit = static_cast<std::uint16_t>(start);
          s.length = static_cast<std::uint16_t>(len);
          const bool fits = signal_bits(s, bytes, &bits);
          ASSERT_EQ(signal_fits(s, bytes), fits) << start << "|" << len << " in " << bytes;
          fitting += fits;
        }
  EXPECT_GT(fitting, 10000);
}

// tests/can/corpus/*.dbc: broken files; the first line says "// expect LINE:COLUMN text".
TEST(Dbc, BrokenCorpusGivesTheExpectedPosition) {
  const auto dir = std::filesystem::path(fsd::testing::source_dir()) / "tests/can/corpus";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".dbc") continue;
    const std::string text = slurp(entry.path());
    std::size_t line = 0, column = 0;
    char what[200] = {};
    ASSERT_EQ(std::sscanf(text.c_str(), "// expect %zu:%zu %199[^\r\n]", &line, &column, what), 3)
        << entry.path();
    TextError err;
    auto r = parse_dbc(text, entry.path().filename().string(), &err);
    ASSERT_FALSE(r) << entry.path();
    EXPECT_EQ(err.line, line) << entry.path() << ": " << err.message;
    EXPECT_EQ(err.column, column) << entry.path() << ": " << err.message;
    EXPECT_NE(err.message.find(what), std::string::npos) << entry.path() << ": " << err.message;
    ++files;
  }
  EXPECT_GE(files, 8);
}

// Random damage to the car's DBC never crashes, and every failure names a real position.
TEST(Dbc, MutatedFilesNeverCrashAndGivePositions) {
  const std::string base = slurp(fsd::testing::data_path("can/fsd.dbc"));
  const std::size_t lines = static_cast<std::size_t>(std::count(base.begin(), base.end(), '\n')) + 1;
  std::mt19937_64 rng(99);
  const char alphabet[] = " \t\r\n\"|@+-:;,()[]0123456789xMmSG_BOCA\x80\xFF\x00";
  int failures = 0;
  for (int n = 0; n < 1500; ++n) {
    std::string s = base;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % s.size();
      switch (rng() % 4) {
        case 0: s[at] = alphabet[rng() % (sizeof alphabet - 1)]; break;
        case 1: s.erase(at, 1 + rng() % 8); break;
        case 2: s.insert(at, 1, alphabet[rng() % (sizeof alphabet - 1)]); break;
        default: s.resize(at); break;
      }
      if (s.empty()) s = "x";
    }
    TextError err;
    auto r = parse_dbc(s, "m.dbc", &err);
    if (!r) {
      ++failures;
      ASSERT_GE(err.line, 1u);
      ASSERT_LE(err.line, lines + 8);
      ASSERT_GE(err.column, 1u);
      ASSERT_FALSE(err.message.empty());
    } else {
      // Whatever parsed must be decodable: every signal fits its message.
      std::vector<std::uint16_t> bits;
      for (const Message& m : r->messages)
        for (const Signal& sig : m.signals) {
          ASSERT_TRUE(signal_bits(sig, m.length, &bits));
        }
    }
  }
  EXPECT_GT(failures, 500);
}

TEST(Dbc, Utf8AndCp1252) {
  EXPECT_TRUE(is_valid_utf8("plain"));
  EXPECT_TRUE(is_valid_utf8("\xC2\xB0" "C \xE2\x82\xAC"));
  EXPECT_FALSE(is_valid_utf8("\xB0" "C"));
  EXPECT_FALSE(is_valid_utf8("\xC0\x80"));  // overlong
  EXPECT_FALSE(is_valid_utf8("\xE2\x82"));  // truncated
  EXPECT_EQ(to_utf8("\xB0" "C"), "\xC2\xB0" "C");
  EXPECT_EQ(to_utf8("\x80\x9F"), "\xE2\x82\xAC\xC5\xB8");
  EXPECT_EQ(to_utf8("\xC2\xB0"), "\xC2\xB0");
}

}  // namespace
}  // namespace fsd::can
