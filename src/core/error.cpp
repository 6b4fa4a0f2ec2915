#include "snell/core/error.h"

#include <cstdio>
#include <cstdlib>

namespace snell {

namespace {
// "file:line:col: path: message", leaving out the parts that are unknown.
std::string format(const SourceLocation& where, const std::string& message) {
    std::string out;
    if (!where.file.empty()) {
        out += where.file;
        if (where.line > 0) {
            out += ':' + std::to_string(where.line);
            if (where.column > 0) out += ':' + std::to_string(where.column);
        }
        out += ": ";
    }
    if (!where.jsonPath.empty()) out += where.jsonPath + ": ";
    return out + message;
}
}  // namespace

UserError::UserError(SourceLocation where, const std::string& message)
    : std::runtime_error(format(where, message)), where_(std::move(where)), message_(message) {}

void checkFailed(const char* condition, const char* file, int line, const std::string& detail) {
    std::fprintf(stderr, "snell: internal error: CHECK(%s) failed at %s:%d%s%s\n", condition, file,
                 line, detail.empty() ? "" : ": ", detail.c_str());
    std::abort();
}

}  // namespace snell
