// What the shared codec library (libmotion_codec.so) exports. The project builds with
// -fvisibility=hidden, so every public header wraps its declarations in
// MOTION_API_BEGIN ... MOTION_API_END: they, and only they, get default visibility.
// Internals (codec/src/) stay hidden. The static archives built from the same objects
// give the same symbols default visibility; the extension links them with
// --exclude-libs,ALL so that it exports only sqlite3_motion_init (docs/install.md).
#pragma once

#if defined(__GNUC__) || defined(__clang__)
#define MOTION_API_BEGIN _Pragma("GCC visibility push(default)")
#define MOTION_API_END _Pragma("GCC visibility pop")
#else
#define MOTION_API_BEGIN
#define MOTION_API_END
#endif
