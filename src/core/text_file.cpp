#include "snell/core/text_file.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "snell/core/error.h"

namespace snell {

std::string readTextFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw UserError(SourceLocation{path, "", 0, 0}, "cannot read the file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw UserError(SourceLocation{path, "", 0, 0}, "cannot read the file");
    return text.str();
}

void writeTextFile(const std::string& path, const std::string& text) {
    namespace fs = std::filesystem;
    // The process id keeps two writers of the same file from sharing a temporary.
    const std::string temporary = path + ".tmp-" + std::to_string(getpid());
    auto fail = [&](const std::string& why) {
        std::error_code ignored;
        fs::remove(temporary, ignored);
        throw UserError(SourceLocation{path, "", 0, 0}, why);
    };
    {
        std::ofstream out(temporary, std::ios::binary);
        out << text;
        out.close();
        if (!out) fail("cannot write the file");
    }
    std::error_code error;
    fs::rename(temporary, path, error);
    if (error) fail("cannot rename into place: " + error.message());
}

}  // namespace snell
