// json_file.cpp: reading the JSON files clshade takes (scene files and jobs files): a
// bounded regular file read whole, JSON syntax errors with their line and column, and
// values quoted (and cut) for messages.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <nlohmann/json.hpp>

#include "clshade/errors.hpp"
#include "scene/scene_internal.hpp"

namespace clshade {

using nlohmann::json;

std::string quote(const std::string& value) {
    constexpr size_t kShown = 64;
    if (value.size() <= kShown) return "\"" + value + "\"";
    return "\"" + value.substr(0, kShown) + "\"... (" + std::to_string(value.size()) + " characters)";
}

std::string quote_path(const std::string& path) {
    constexpr size_t kWhole = 160, kHead = 48, kTail = 96;
    if (path.size() <= kWhole) return "\"" + path + "\"";
    return "\"" + path.substr(0, kHead) + "..." + path.substr(path.size() - kTail) + "\" (" +
           std::to_string(path.size()) + " characters)";
}

std::string read_text_file(const std::string& path, const std::string& what, size_t limit) {
    // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below.
    int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) throw InputError(path + ": cannot open " + what + ": " + std::strerror(errno));
    struct stat st;
    std::string text;
    try {
        if (fstat(fd, &st) != 0) throw InputError(path + ": cannot read " + what + ": " + std::strerror(errno));
        if (!S_ISREG(st.st_mode)) throw InputError(path + ": " + what + " is not a regular file");
        if (size_t(st.st_size) > limit) {
            throw InputError(path + ": " + what + " has " + std::to_string(st.st_size) + " bytes; at most " +
                             std::to_string(limit) + " are read");
        }
        text.resize(size_t(st.st_size));
        size_t done = 0;
        while (done < text.size()) {
            ssize_t n = read(fd, &text[done], text.size() - done);
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) throw InputError(path + ": cannot read " + what + ": " + std::strerror(errno));
            if (n == 0) break;  // the file shrank meanwhile
            done += size_t(n);
        }
        text.resize(done);
    } catch (...) {
        close(fd);
        throw;
    }
    close(fd);
    return text;
}

json parse_json(const std::string& text, const std::string& name) {
    try {
        return json::parse(text);
    } catch (const json::exception& e) {
        // nlohmann's message carries the line and column; drop its "[json.exception...]"
        // tag, and cut what it quotes of the text.
        std::string msg = e.what();
        auto pos = msg.find("] ");
        if (pos != std::string::npos) msg = msg.substr(pos + 2);
        if (msg.size() > 300) msg = msg.substr(0, 300) + "...";
        throw InputError(name + ": invalid JSON: " + msg);
    }
}

}  // namespace clshade
