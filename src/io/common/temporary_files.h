#pragma once
// Files that exist only while a write is in progress (AtomicFileWriter's temporaries, a staged
// file set's new files), remembered so that Ctrl-C or a kill leaves none behind: a command-line
// program calls removeTemporariesOnInterrupt() once; SIGINT, SIGTERM or SIGHUP then deletes every
// one still registered before the process ends with the signal. SIGKILL cannot be caught: the
// temporaries' names start with '.' and end in ".tmp.*" or ".staged.*" so they are easy to spot.
//
// Thread safety: register and forget from any thread; the handler is async-signal-safe.

#include <string>

namespace pcan::io {

// Returns a token for forgetTemporary(), or -1 when the registry is full (then the file is just not
// cleaned up on interrupt).
int registerTemporary(const std::string& path) noexcept;
void forgetTemporary(int token) noexcept;

// Deletes every registered file now (async-signal-safe).
void removeTemporariesNow() noexcept;

// Installs the SIGINT/SIGTERM/SIGHUP handler: removes the temporaries, then dies of the signal as
// it would have (exit status 128 + signal number in a shell).
void removeTemporariesOnInterrupt();

// While one of these lives (on any thread), an interrupt waits: the handler only notes it, and the
// last one to end acts on it. A signal may land on any thread (TBB's workers too), so masking the
// committing thread alone would not keep a set of renames whole.
class InterruptHold {
 public:
  InterruptHold() noexcept;
  ~InterruptHold();
  InterruptHold(const InterruptHold&) = delete;
  InterruptHold& operator=(const InterruptHold&) = delete;
};

}  // namespace pcan::io
