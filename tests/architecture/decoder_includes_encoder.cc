// Must not compile: a decoder-side source (no MOTION_ENCODER_SIDE) that
// includes an encoder header (tests/architecture/CMakeLists.txt).
#include "channels/channel_decoder.h"
#include "channels/channel_encoder.h"

int main() { return 0; }
