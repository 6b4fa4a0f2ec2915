#pragma once
// User errors and invariant checks.
//
// A user error (bad scene, bad option, missing file) is one exception type that
// carries where it happened: the file, the JSON path and, when known, line:column.
// Only the CLI catches it. Invariants (programming errors) use SNELL_CHECK.
#include <stdexcept>
#include <string>

namespace snell {

struct SourceLocation {
    std::string file;      // scene file or other input; may be empty
    std::string jsonPath;  // e.g. "lights[2].cutoff"; may be empty
    int line = 0;          // 1-based; 0 when unknown
    int column = 0;        // 1-based; 0 when unknown
};

class UserError : public std::runtime_error {
  public:
    UserError(SourceLocation where, const std::string& message);
    explicit UserError(const std::string& message) : UserError(SourceLocation{}, message) {}

    const SourceLocation& where() const { return where_; }
    const std::string& message() const { return message_; }

  private:
    SourceLocation where_;
    std::string message_;
};

[[noreturn]] void checkFailed(const char* condition, const char* file, int line,
                              const std::string& detail);

}  // namespace snell

// Invariants: a failing CHECK is a bug in snell, never the user's input.
#define SNELL_CHECK(cond)                                                 \
    do {                                                                  \
        if (!(cond)) ::snell::checkFailed(#cond, __FILE__, __LINE__, {}); \
    } while (0)
#define SNELL_CHECK_MSG(cond, detail)                                           \
    do {                                                                        \
        if (!(cond)) ::snell::checkFailed(#cond, __FILE__, __LINE__, (detail)); \
    } while (0)
#ifndef NDEBUG
#define SNELL_DCHECK(cond) SNELL_CHECK(cond)
#else
#define SNELL_DCHECK(cond) \
    do {                   \
    } while (0)
#endif
