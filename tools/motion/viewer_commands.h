// The commands that show motion (docs/viewer.md): motion thumbnail, motion serve.
#pragma once

#include "cli.h"

namespace motion::cli {

int run_thumbnail(const Args& args);  // cmd_thumbnail.cc
int run_serve(const Args& args);      // cmd_serve.cc

}  // namespace motion::cli
