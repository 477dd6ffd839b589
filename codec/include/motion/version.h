// The library's version.
#pragma once

namespace motion {

// "0.1.0": the codec library's version (the stream format has its own number).
const char* version_string();

}  // namespace motion
