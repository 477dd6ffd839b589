// `motion bench plot CSV OUT.png`: rate-distortion curves of `motion bench rd` output.
#pragma once

#include "cli.h"

namespace motion::cli {

int bench_plot(const Args& args);

}  // namespace motion::cli
