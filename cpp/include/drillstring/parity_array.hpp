// Per-index values stored with the even indices first, then the odd ones.
//
// On the diamond lattice (wave.hpp) the nodes active at one step all have the same parity, and node j reads and
// writes the lattice slots j−1 and j and its own speed. Stored in index order those accesses have stride 2,
// which the vector units handle with shuffles and element-wise stores; stored by parity every stream of one
// step is contiguous (slots j−1 of all active nodes are consecutive in one half, slots j in the other). The
// values and the arithmetic are the same, so the results are bit-identical to index-order storage.
#pragma once
#include <cstddef>
#include <vector>

namespace drillstring {

class ParityArray {
public:
    ParityArray() = default;
    explicit ParityArray(const std::vector<double>& in_index_order) { assign(in_index_order); }

    void assign(const std::vector<double>& in_index_order) {
        size_ = in_index_order.size();
        odd_start_ = (size_ + 1) / 2;
        data_.resize(size_);
        // One loop per half (no parity test per value): capacities are split again at every step of a well case.
        const double* in = in_index_order.data();
        double* out = data_.data();
        for (std::size_t k = 0; k < odd_start_; ++k) out[k] = in[2 * k];
        for (std::size_t k = 0; k < size_ / 2; ++k) out[odd_start_ + k] = in[2 * k + 1];
    }
    void assign(std::size_t n, double value) {
        size_ = n;
        odd_start_ = (n + 1) / 2;
        data_.assign(n, value);
    }
    std::vector<double> in_index_order() const {
        std::vector<double> out(size_);
        for (std::size_t j = 0; j < size_; ++j) out[j] = data_[slot(j)];
        return out;
    }

    std::size_t size() const { return size_; }
    double operator[](std::size_t j) const { return data_[slot(j)]; }
    double& operator[](std::size_t j) { return data_[slot(j)]; }
    double front() const { return (*this)[0]; }
    double back() const { return (*this)[size_ - 1]; }
    double& front() { return (*this)[0]; }
    double& back() { return (*this)[size_ - 1]; }

    // The value of index 2k is even()[k], of index 2k + 1 odd()[k].
    double* even() { return data_.data(); }
    double* odd() { return data_.data() + odd_start_; }
    const double* even() const { return data_.data(); }
    const double* odd() const { return data_.data() + odd_start_; }
    // The half holding indices of parity p (0 even, 1 odd).
    double* half(unsigned p) { return p ? odd() : even(); }
    const double* half(unsigned p) const { return p ? odd() : even(); }

    // The values in storage order (even indices, then odd): for what takes them in any order (a count).
    std::vector<double>::const_iterator begin() const { return data_.begin(); }
    std::vector<double>::const_iterator end() const { return data_.end(); }

    bool operator==(const ParityArray& o) const { return size_ == o.size_ && data_ == o.data_; }

    // Where index j of an array of n values is stored (the offset from even()).
    static std::size_t slot_of(std::size_t j, std::size_t n) { return (j & 1u) ? (n + 1) / 2 + (j >> 1) : (j >> 1); }

private:
    std::size_t slot(std::size_t j) const { return (j & 1u) ? odd_start_ + (j >> 1) : (j >> 1); }
    std::vector<double> data_;
    std::size_t size_ = 0, odd_start_ = 0;
};

}  // namespace drillstring
