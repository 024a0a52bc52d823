#pragma once
// `jamlab-worker --spare`: a worker started ahead of its job. The local executor keeps one
// waiting while another runs, so that a job's start costs a write to a socket rather than a
// process start (dynamic loading, static initialisers: most of the orchestrator's overhead on
// short jobs; docs/performance.md).
//
// Protocol, on file descriptor 0 (one end of a socket pair; docs/worker-contract.md):
//   1. the spare writes one byte 'R' once it is loaded and ready;
//   2. the executor sends NUL-terminated strings: the stdout file, the stderr file, then the
//      command line after the program name ("run", JOB.json, "--out", DIR, ...), and closes
//      its end;
//   3. the spare opens the two files as its stdout and stderr (appending), takes /dev/null as
//      stdin and runs that command line as if it had been given it.
// End of input before the strings are complete (the executor gone, or giving the spare up)
// ends the spare quietly with exit code 0, having written nothing; stdout or stderr files that
// cannot be opened end it with 127, as a worker that cannot be started (local_executor.cpp).
#include <string>
#include <variant>
#include <vector>

namespace jamlab {

// Runs steps 1 to 3; returns the command line (without the program name), or the exit code
// to end with.
std::variant<std::vector<std::string>, int> await_spare_job();

}  // namespace jamlab
