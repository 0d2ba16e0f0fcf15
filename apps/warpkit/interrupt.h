#pragma once
// Ctrl-C (SIGINT) for every command: the first one sets the cancel flag that every library call
// is given through RunOptions, so the running operation stops with Cancelled (exit 130, its
// temporary file removed, OUT as it was). A step that does not check the flag is stopped by a
// watchdog 0.4 s later (_exit(130), no temporary file can be open then: writes check the flag).
// A second Ctrl-C ends the process at once.

#include "progress_printer.h"
#include "warpkit/core/run_options.h"

namespace warpkit::cli {

/// Installs the SIGINT handler (main.cpp, once).
void install_interrupt_handler();

/// RunOptions with the process's cancel flag and, if `printer` is given and enabled, its
/// progress line. For tests, WARPKIT_TEST_INTERRUPT_AT=STAGE raises SIGINT the first time the
/// library reports progress in STAGE ("binding", "sampling", …), so cancellation is tested
/// without timing.
RunOptions run_options(ProgressPrinter* printer = nullptr);

}  // namespace warpkit::cli
