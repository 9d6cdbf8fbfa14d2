// The peer side of the SLCAN rigs (slcan_rig.cpp, slcan_stream_rig.cpp): the Lawicel lines the
// transport wrote, byte by byte, as frames; any line that is not a frame fails the test.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "wam/can/slcan.h"

namespace wam::test::contract {

class SlcanPeerLines {
 public:
  // True when `ch` ended a line, which was a frame (into f).
  bool feed(char ch, can::CanFrame& f) {
    if (!reader_.feed(ch)) return false;
    can::CanFrame g;
    const can::SlcanLine k = can::slcan_decode(reader_.line(), reader_.length(), g);
    EXPECT_EQ(k, can::SlcanLine::kFrame) << "the transport wrote a line that is not a frame: '"
                                         << std::string(reader_.line(), reader_.length()) << "'";
    if (k != can::SlcanLine::kFrame) return false;
    f = g;
    return true;
  }

 private:
  can::SlcanLineReader reader_;
};

}  // namespace wam::test::contract
