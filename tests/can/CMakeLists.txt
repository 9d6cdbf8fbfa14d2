# Tests of the CAN layer (firmware/include/wam/can/): the Barrett puck protocol against byte
# vectors from its definition. wam_test() is defined in tests/CMakeLists.txt.
wam_test(test_puck_protocol LABELS can protocol)
wam_test(test_timing_report LABELS can protocol)
# The SLCAN transport over a byte stream (slcan_stream.h: the processor-in-the-loop bus).
wam_test(test_slcan_stream LABELS can slcan)
