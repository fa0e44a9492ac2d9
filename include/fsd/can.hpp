// SPDX-License-Identifier: MIT
#pragma once
// fsd::can — DBC databases, the signal codec, candump logs, replay and CAN transports
// (SocketCAN, candump replay, in-process loopback). A compiled module used by the apps.
#include "fsd/can/candump.hpp"
#include "fsd/can/codec.hpp"
#include "fsd/can/dbc.hpp"
#include "fsd/can/frame.hpp"
#include "fsd/can/loopback.hpp"
#include "fsd/can/replay.hpp"
#include "fsd/can/socketcan.hpp"
#include "fsd/can/text_error.hpp"
#include "fsd/can/transport.hpp"
