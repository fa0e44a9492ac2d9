# SPDX-License-Identifier: MIT
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(DBC ${DATA}/can/fsd.dbc)

# info: the table and the JSON keys/counts of the car's DBC.
run(0 o e info ${DBC})
expect_contains("${o}" "14 messages, 58 signals")
expect_contains("${o}" "0x18FF0120  GNSS_Position")
run(0 o e info ${DBC} --json)
expect_contains("${o}" "{\"messages\":[{\"id\":160,\"name\":\"AS_Status\",\"length\":8,\"signals\":5},")
expect_contains("${o}" "{\"id\":419365152,\"name\":\"GNSS_Position\",\"length\":8,\"signals\":2}")

# encode -> candump line -> decode gives the values back (names from value tables too).
run(0 o e encode ${DBC} GSS_Velocity GSS_Vx=12.34 GSS_Vy=-0.5 GSS_Status=3)
expect_contains("${o}" "can0 100#04D2FFCE00000300")
string(STRIP "${o}" gss)
run(0 o e encode ${DBC} AS_Status AS_State=AS_DRIVING AMI_Mission=TRACKDRIVE Lap_Counter=3 --interface vcan0)
expect_contains("${o}" "vcan0 0A0#2303000000000000")
string(STRIP "${o}" as)
run(0 o e encode ${DBC} GNSS_Position GNSS_Latitude=49.9275 GNSS_Longitude=11.5859)
string(STRIP "${o}" gnss)
file(WRITE ${WORK}/drive.log "(1.000000) ${gss}\n(1.010000) ${as}\n(1.020000) ${gnss}\n(1.030000) can0 7AB#01\n")
run(0 o e decode ${DBC} ${WORK}/drive.log)
expect_contains("${o}" "(1.000000) can0 GSS_Velocity: GSS_Vx=12.34 m/s GSS_Vy=-0.50 m/s GSS_Slip_Angle=0.00 deg GSS_Status=3")
expect_contains("${o}" "(1.010000) vcan0 AS_Status: AS_State=AS_DRIVING(3) AMI_Mission=TRACKDRIVE(4) Lap_Counter=3")
expect_contains("${o}" "GNSS_Latitude=49.9275000 deg GNSS_Longitude=11.5859000 deg")
expect_contains("${o}" "7AB (unknown id)")

# Bad log lines: file:line:column on stderr, the good lines still decoded, exit 2.
file(WRITE ${WORK}/bad.log "(1.0) can0 100#04D2FFCE00000300\n(1.1) can0 100#0\n")
run(2 o e decode ${DBC} ${WORK}/bad.log)
expect_contains("${e}" "bad.log:2:16: odd number of hex digits in the data")
expect_contains("${o}" "GSS_Vx=12.34 m/s")
file(WRITE ${WORK}/short.log "(1.0) can0 100#04D2\n")
run(2 o e decode ${DBC} ${WORK}/short.log)
expect_contains("${e}" "short.log:1:1: frame of GSS_Velocity has 2 bytes, the message needs 8")

# Broken DBC files: file:line:column, exit 2 (CRLF and cp1252 files from the test corpus).
file(WRITE ${WORK}/broken.dbc [=[VERSION ""
BU_: A
BO_ 100 M: 2 A
 SG_ S : 10|8@1+ (1,0) [0|0] "" A
]=])
run(2 o e info ${WORK}/broken.dbc)
expect_contains("${e}" "broken.dbc:4:6: signal 'S' (start bit 10, 8 bits) does not fit the 2-byte message M")
file(WRITE ${WORK}/overlap.dbc [=[BU_: A
BO_ 100 M: 8 A
 SG_ S : 0|8@1+ (1,0) [0|0] "" A
 SG_ T : 4|8@1+ (1,0) [0|0] "" A
]=])
run(2 o e decode ${WORK}/overlap.dbc ${WORK}/drive.log)
expect_contains("${e}" "overlap.dbc:4:6: signal 'T' overlaps signal 'S' in M")
run(2 o e info ${CORPUS}/crlf_missing_bar.dbc)
expect_contains("${e}" "crlf_missing_bar.dbc:4:12: expected '|' between start bit and length")
run(2 o e info ${CORPUS}/cp1252_bad_number.dbc)
expect_contains("${e}" "cp1252_bad_number.dbc:4:26: malformed number")
run(2 o e info ${WORK}/missing.dbc)
expect_contains("${e}" "cannot open file")

# --lenient loads what cantools' non-strict mode loads, each problem a warning at its position.
run(0 o e decode ${WORK}/overlap.dbc ${WORK}/drive.log --lenient)
expect_contains("${e}" "overlap.dbc:4:6: warning: signal 'T' overlaps signal 'S' in M (lenient:")
file(WRITE ${WORK}/wide_id.dbc "BU_: A\nBO_ 2365 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" A\n")
run(2 o e info ${WORK}/wide_id.dbc)
expect_contains("${e}" "wide_id.dbc:2:5: standard id 0x93D exceeds 0x7FF")
run(0 o e info ${WORK}/wide_id.dbc --lenient)
expect_contains("${e}" "wide_id.dbc:2:5: warning: standard id 0x93D exceeds 0x7FF")
expect_contains("${o}" "0x0000093D  M")
file(WRITE ${WORK}/empty.dbc "VERSION \"\"\n")
run(2 o e info ${WORK}/empty.dbc)
expect_contains("${e}" "empty.dbc:2:1: no messages (BO_) in the file")
run(0 o e info ${WORK}/empty.dbc --lenient)
expect_contains("${o}" "0 messages")

# A remote frame is a request, reported as such: never decoded as all-zero values.
file(WRITE ${WORK}/remote.log "(1.0) can0 100#R8\n(1.1) ${gss}\n")
run(0 o e decode ${DBC} ${WORK}/remote.log)
expect_contains("${o}" "(1.000000) can0 GSS_Velocity: remote request (no data)")
expect_contains("${o}" "(1.100000) can0 GSS_Velocity: GSS_Vx=12.34 m/s")

# Encode errors: unknown message/signal, out of range, mux page mismatch.
run(2 o e encode ${DBC} NoSuchMessage)
run(2 o e encode ${DBC} GSS_Velocity Nope=1)
run(2 o e encode ${DBC} Steering_Command Steer_Angle_Request=0.9)
expect_contains("${e}" "outside [")
run(2 o e encode ${DBC} DCU_Diagnostics Diag_Page=0 Diag_SLAM_Particles=5)
expect_contains("${e}" "not selected by the value of multiplexor 'Diag_Page'")
run(2 o e encode ${DBC} AS_Status AS_State=FLYING)
# Usage errors.
run(2 o e)
expect_contains("${e}" "fsd-can: missing command")
run(2 o e frobnicate)
expect_contains("${e}" "fsd-can: unknown command 'frobnicate'")
run(2 o e info)
expect_contains("${e}" "fsd-can: info needs FILE.dbc")
run(2 o e decode ${DBC})
expect_contains("${e}" "fsd-can: decode needs LOG")
run(2 o e info ${DBC} --bogus)
expect_contains("${e}" "fsd-can: unknown argument '--bogus'")
run(2 o e encode ${DBC} GSS_Velocity GSS_Vx=1 --interface)
expect_contains("${e}" "fsd-can: --interface needs a value")
