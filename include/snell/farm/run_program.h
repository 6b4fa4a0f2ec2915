#pragma once
// Runs another program (sbatch, squeue, sacct, scancel) without a shell and collects what
// it prints: arguments go through as they are, so no scene or folder name is ever parsed
// by a shell on the submitting side.
#include <string>
#include <vector>

namespace snell {

struct ProgramResult {
    bool started = false;  // false: not found on PATH or not executable (`error` says why)
    int exitCode = -1;     // the exit status; -1 when killed by a signal or not started
    std::string out, err;  // its stdout and stderr
    std::string error;     // why it did not start
};

// Runs argv[0], looked up on PATH, with `argv`, and waits for it.
ProgramResult runProgram(const std::vector<std::string>& argv);

}  // namespace snell
