#include "fmi/importer_strings.hpp"

#include <cctype>

namespace drillstring::fmu {

namespace {
int hex_value(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}
}  // namespace

std::string file_uri_to_path(const char* uri) {
    if (!uri) return "";
    std::string u(uri);
    if (u.compare(0, 5, "file:") != 0) return "";
    std::string rest = u.substr(5);
    if (rest.compare(0, 2, "//") == 0) {
        // file://host/path: only an empty host or localhost is a local file.
        const std::size_t slash = rest.find('/', 2);
        const std::string host = rest.substr(2, slash == std::string::npos ? std::string::npos : slash - 2);
        if (!host.empty() && host != "localhost") return "";
        rest = slash == std::string::npos ? "/" : rest.substr(slash);
    }
    if (rest.empty() || rest[0] != '/') return "";
    std::string path;
    for (std::size_t i = 0; i < rest.size(); ++i) {
        if (rest[i] == '%' && i + 2 < rest.size() && hex_value(rest[i + 1]) >= 0 && hex_value(rest[i + 2]) >= 0) {
            path += static_cast<char>(hex_value(rest[i + 1]) * 16 + hex_value(rest[i + 2]));
            i += 2;
        } else {
            path += rest[i];
        }
    }
#ifdef _WIN32
    // file:///C:/dir/ names the Windows path C:/dir/ (the URI's path keeps a slash before the drive).
    if (path.size() >= 3 && path[0] == '/' && std::isalpha(static_cast<unsigned char>(path[1])) && path[2] == ':')
        path.erase(0, 1);
#endif
    if (path.back() != '/') path += '/';
    return path;
}

bool is_absolute_path(const std::string& path) {
    if (!path.empty() && path[0] == '/') return true;
#ifdef _WIN32
    if (path.size() >= 2 && path[0] == '\\' && path[1] == '\\') return true;
    if (path.size() >= 3 && std::isalpha(static_cast<unsigned char>(path[0])) && path[1] == ':' &&
        (path[2] == '\\' || path[2] == '/'))
        return true;
#endif
    return false;
}

std::string directory_path(const char* path) {
    if (!path || !*path) return "";
    std::string p(path);
    if (p.back() != '/') p += '/';
    return p;
}

std::string escape_percent(const std::string& s) {
    if (s.find('%') == std::string::npos) return s;
    std::string out;
    out.reserve(s.size() + 8);
    for (char c : s) {
        out += c;
        if (c == '%') out += '%';
    }
    return out;
}

}  // namespace drillstring::fmu
