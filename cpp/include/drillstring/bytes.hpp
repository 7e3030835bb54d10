// Little-endian byte writer and reader for serialised states (simulator, controllers, FMU snapshots).
// Values are written by shifts, so the bytes are the same on every host. Reading past the end throws
// StateError("<what> is truncated").
#pragma once
#include <cstdint>
#include <cstring>
#include <deque>
#include <string>
#include <vector>

#include "errors.hpp"

namespace drillstring {

struct ByteWriter {
    std::vector<std::uint8_t> out;

    void u8(std::uint8_t v) { out.push_back(v); }
    void u32(std::uint32_t v) {
        for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    }
    void u64(std::uint64_t v) {
        for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    }
    void f64(double x) {
        std::uint64_t bits;
        std::memcpy(&bits, &x, 8);
        u64(bits);
    }
    void raw(const std::uint8_t* p, std::size_t n) { out.insert(out.end(), p, p + n); }  // no length
    void bytes(const std::uint8_t* p, std::size_t n) {  // length, then the bytes
        u64(n);
        raw(p, n);
    }
    void bytes(const std::vector<std::uint8_t>& b) { bytes(b.data(), b.size()); }
    void str(const std::string& s) { bytes(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()); }
    template <class Seq>
    void vec(const Seq& v) {  // count, then the doubles (a vector or a deque)
        u64(v.size());
        for (double x : v) f64(x);
    }
};

struct ByteReader {
    const std::uint8_t* p;
    std::size_t left;
    const char* what = "serialised state";

    void need(std::size_t n) const {
        if (n > left) throw StateError(std::string(what) + " is truncated");
    }
    std::uint64_t uint(int n) {
        need(static_cast<std::size_t>(n));
        std::uint64_t v = 0;
        for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
        p += n;
        left -= static_cast<std::size_t>(n);
        return v;
    }
    std::uint8_t u8() { return static_cast<std::uint8_t>(uint(1)); }
    std::uint32_t u32() { return static_cast<std::uint32_t>(uint(4)); }
    std::uint64_t u64() { return uint(8); }
    double f64() {
        const std::uint64_t bits = u64();
        double x;
        std::memcpy(&x, &bits, 8);
        return x;
    }
    void raw(std::uint8_t* dst, std::size_t n) {
        need(n);
        std::memcpy(dst, p, n);
        p += n;
        left -= n;
    }
    std::vector<std::uint8_t> bytes() {
        const std::uint64_t n = u64();
        need(n);
        std::vector<std::uint8_t> v(p, p + n);
        p += n;
        left -= n;
        return v;
    }
    std::string str() {
        const std::vector<std::uint8_t> b = bytes();
        return std::string(b.begin(), b.end());
    }
    std::vector<double> vec() {
        const std::uint64_t n = u64();
        if (n > left / 8) throw StateError(std::string(what) + " is truncated");
        std::vector<double> v(n);
        for (double& x : v) x = f64();
        return v;
    }
    std::deque<double> deq() {
        const std::vector<double> v = vec();
        return std::deque<double>(v.begin(), v.end());
    }
};

}  // namespace drillstring
