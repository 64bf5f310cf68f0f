// The progress line on stderr while an experiment runs.
#pragma once

#include "labecop/labecop.h"

namespace cli {

struct ProgressState {
  bool tty = false;    // redraw one line in place
  bool plain = false;  // --progress without a terminal: a line every 2 s and the last
  double last_print = -1.0;
};

// An lbc_progress_fn; payload is a ProgressState.
int print_progress(const lbc_progress* progress, void* payload);

}  // namespace cli
