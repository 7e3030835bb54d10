// FNV-1a (64 bit) over NUL-terminated text fields or raw bytes, and the GUID form of two such hashes. The variable
// tables hash their entries with it to make the FMU instantiation tokens (GUIDs): any change of a name,
// unit, causality, range or default changes the token.
#pragma once
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

namespace drillstring {

struct Fnv1a {
    std::uint64_t h;  // the offset basis on construction (several bases give independent hashes)
    void add(const char* s) {  // the text and its terminating NUL, so fields cannot run together
        const std::size_t n = std::strlen(s) + 1;
        for (std::size_t i = 0; i < n; ++i) {
            h ^= static_cast<unsigned char>(s[i]);
            h *= 1099511628211ull;
        }
    }
    void add(const std::uint8_t* p, std::size_t n) {  // raw bytes (the checksum of a serialized state)
        for (std::size_t i = 0; i < n; ++i) {
            h ^= p[i];
            h *= 1099511628211ull;
        }
    }
    void add(double x) {  // by its shortest exact decimal text: the same on every platform
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.17g", x);
        add(buf);
    }
};

inline constexpr std::uint64_t kFnvOffsetBasis = 14695981039346656037ull;

// "{8-4-4-4-12}" from the bits of two hashes.
inline std::string format_guid(std::uint64_t a, std::uint64_t b) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "{%08llx-%04llx-%04llx-%04llx-%012llx}", static_cast<unsigned long long>(a >> 32),
                  static_cast<unsigned long long>((a >> 16) & 0xffff), static_cast<unsigned long long>(a & 0xffff),
                  static_cast<unsigned long long>(b >> 48), static_cast<unsigned long long>(b & 0xffffffffffffull));
    return buf;
}

}  // namespace drillstring
