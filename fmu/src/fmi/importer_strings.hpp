// Strings between an importer and the FMU: the resource location each FMI version passes, turned into a
// native folder, and messages made safe for FMI 2's printf-style logger.
#pragma once
#include <string>

namespace drillstring::fmu {

// "file:///a/b%20c/" → "/a/b c/" (with a trailing '/'); "" when the URI is not a local file URI (FMI 2).
std::string file_uri_to_path(const char* uri);
// A native directory path with a trailing '/' ("" for NULL or empty) (FMI 3).
std::string directory_path(const char* path);
// printf-style loggers (FMI 2) would interpret '%' in our messages.
std::string escape_percent(const std::string& s);

// Whether a file path is absolute on the platform the binary runs on: "/..." everywhere, and on Windows
// also a drive ("C:\\...", "C:/...") or a UNC path ("\\\\server\\...").
bool is_absolute_path(const std::string& path);

}  // namespace drillstring::fmu
